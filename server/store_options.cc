#include "server/store_options.h"

#include <filesystem>

#include "common/errors.h"

namespace cleanmap::server {

mapstore::MapStoreConfig StoreConfig(const CommandLine& cl, StoreAccess access) {
  mapstore::MapStoreConfig config;
  config.path = cl.Required("--db");
  if (access != StoreAccess::kCreate && !mapstore::IsPostgresUrl(config.path) &&
      !std::filesystem::exists(config.path)) {
    throw NotFound("no such database '" + config.path + "'");
  }
  config.read_only = access == StoreAccess::kRead;
  config.human.footprint_radius_m =
      cl.Number("--footprint-radius", config.human.footprint_radius_m);
  if (!(config.human.footprint_radius_m > 0.0 && config.human.footprint_radius_m <= 200.0)) {
    throw InvalidInput("--footprint-radius must be in (0, 200] m");
  }
  return config;
}

}  // namespace cleanmap::server

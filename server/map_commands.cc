#include "server/map_commands.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "mapstore/map_store.h"
#include "server/store_options.h"

namespace cleanmap::server {
namespace {

int ExportMapCommand(const CommandLine& cl, std::ostream& out) {
  mapstore::MapStore store(StoreConfig(cl, StoreAccess::kRead));
  const std::string site = cl.Required("--site");
  store.GetSite(site);
  const auto map = store.GetStaticMap(site);
  if (!map || map->width == 0)
    throw NotFound("site '" + site + "' has no static map yet", "static-map-not-found");
  const std::filesystem::path dir = cl.Required("--out");
  std::filesystem::create_directories(dir);
  // PGM, map_server's way: the first row is the top of the map (highest y); occupied 0 (black),
  // free 254, unknown 205.
  std::ofstream pgm(dir / "map.pgm", std::ios::binary);
  pgm << "P5\n" << map->width << " " << map->height << "\n255\n";
  for (int32_t row = 0; row < map->height; ++row) {
    const int32_t j = map->height - 1 - row;
    for (int32_t i = 0; i < map->width; ++i) {
      const int8_t v = map->cells[static_cast<size_t>(j) * map->width + i];
      pgm.put(static_cast<char>(v < 0 ? 205 : v == 0 ? 254 : 0));
    }
  }
  std::ofstream yaml(dir / "map.yaml");
  yaml << "image: map.pgm\n"
       << "resolution: " << map->cell_size << "\n"
       << "origin: [" << map->i0 * map->cell_size << ", " << map->j0 * map->cell_size << ", 0.0]\n"
       << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  std::ofstream(dir / "site.bt", std::ios::binary) << map->octree;
  if (!pgm || !yaml) throw InvalidInput(dir.string() + ": cannot write");
  out << nlohmann::json{{"site", site},
                        {"width", map->width},
                        {"height", map->height},
                        {"resolution", map->cell_size},
                        {"files", {"map.yaml", "map.pgm", "site.bt"}}}
             .dump()
      << "\n";
  return 0;
}

}  // namespace

std::vector<CommandSpec> MapCommands() {
  return {{"export-map",
           "Write a site's static map for ROS map_server (map.yaml + map.pgm) and its OctoMap "
           "(site.bt)",
           {RequiredOption("--db", "the map store (SQLite file)"),
            RequiredOption("--site", "site id"), RequiredOption("--out", "output folder")},
           "",
           ExportMapCommand}};
}

}  // namespace cleanmap::server

// The static_maps table: per site one static map (static_map.h), replaced as a whole.
// mapstore-internal.
//
// Like every repository here, it only runs SQL: the caller (MapStore) holds its mutex and, for
// writes, an open Transaction; it never locks, opens transactions or calls another repository.
// The caller checks that the site exists and bumps its data version.
#pragma once

#include <optional>
#include <string>

#include "common/clock.h"
#include "maps/static_map.h"

namespace cleanmap::mapstore {

class Database;

// Throws InvalidInput unless the map has width x height cells.
void ValidateStaticMap(const maps::StaticMap& map);

class StaticMapRepository {
 public:
  StaticMapRepository(Database& db, const Clock& clock) : db_(db), clock_(clock) {}

  void Put(const std::string& site_id, const maps::StaticMap& map);
  std::optional<maps::StaticMap> Find(const std::string& site_id);

 private:
  Database& db_;
  const Clock& clock_;  // stamps updated_at
};

}  // namespace cleanmap::mapstore

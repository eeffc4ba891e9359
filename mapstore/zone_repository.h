// The zones table: named polygons per site, stored as packed float64 (x, y) vertices.
// mapstore-internal.
//
// Like every repository here, it only runs SQL: the caller (MapStore) holds its mutex and, for
// writes, an open Transaction; it never locks, opens transactions or calls another repository.
// The caller checks that the site exists and bumps its data version.
#pragma once

#include <string>
#include <vector>

#include "maps/mission_data.h"

namespace cleanmap::mapstore {

class Database;

// Throws InvalidInput unless the name has 1..128 characters and the polygon at least 3 finite
// vertices enclosing a non-zero area.
void ValidateZone(const maps::Zone& zone);

class ZoneRepository {
 public:
  explicit ZoneRepository(Database& db) : db_(db) {}

  void Put(const std::string& site_id, const maps::Zone& zone);      // replaces one of that name
  std::vector<maps::Zone> List(const std::string& site_id);          // by name
  bool Delete(const std::string& site_id, const std::string& name);  // whether it existed

 private:
  Database& db_;
};

}  // namespace cleanmap::mapstore

// The sites table: one row per site with its time zone, grid and slot scheme, and the site's
// data version, which every change to its layers, zones or static map bumps (so a cache keyed on
// it is never stale). mapstore-internal.
//
// Like every repository here, it only runs SQL: the caller (MapStore) holds its mutex and, for
// writes, an open Transaction; it never locks, opens transactions or calls another repository.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/clock.h"
#include "maps/mission_data.h"

namespace cleanmap::mapstore {

class Database;

// Throws InvalidInput unless the id, cell size, time zone, slot length and opening hours are
// acceptable.
void ValidateSite(const maps::Site& site);

class SiteRepository {
 public:
  SiteRepository(Database& db, const Clock& clock) : db_(db), clock_(clock) {}

  void Insert(const maps::Site& site);  // Conflict if the id exists
  // A site's name and opening hours; NotFound, or Conflict for a change to anything else.
  void Update(const maps::Site& site);
  std::optional<maps::Site> Find(const std::string& id);
  maps::Site Get(const std::string& id);  // NotFound
  std::vector<maps::Site> List();         // by id

  void BumpDataVersion(const std::string& site_id);
  int64_t DataVersion(const std::string& site_id);  // NotFound

 private:
  Database& db_;
  const Clock& clock_;  // stamps created_at
};

}  // namespace cleanmap::mapstore

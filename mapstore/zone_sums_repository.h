// The zone_mission_sums table: per zone, mission and slot, the zone's share of the mission's
// observed-seconds and person-seconds layers (maps/zone_presence.h), so that planning reads a
// few rows per mission rather than the mission's tiles. zone_sums_pending lists the sites whose
// missions were stored before the table existed, until they are filled. mapstore-internal.
//
// Like every repository here, it only runs SQL: the caller (MapStore) holds its mutex and, for
// writes, an open Transaction; it never locks, opens transactions or calls another repository.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "maps/zone_presence.h"
#include "mapstore/map_store.h"

namespace cleanmap::mapstore {

class SqliteDb;

class ZoneSumsRepository {
 public:
  explicit ZoneSumsRepository(SqliteDb& db) : db_(db) {}

  // Replaces the mission's rows, of every zone, by `sums`.
  void ReplaceMission(const std::string& mission_id,
                      const std::vector<maps::ZoneMissionSums>& sums);
  // Adds rows for the mission (of zones it has none of).
  void Insert(const std::string& mission_id, const std::vector<maps::ZoneMissionSums>& sums);
  // Drops the zone's rows of every mission of the site.
  void DeleteZone(const std::string& site_id, const std::string& zone);
  // The site's rows by zone name, each zone's by mission id and slot.
  std::map<std::string, std::vector<MissionZoneSums>> Read(const std::string& site_id);

  std::vector<std::string> PendingSites();
  bool IsPending(const std::string& site_id);
  void ClearPending(const std::string& site_id);

 private:
  SqliteDb& db_;
};

}  // namespace cleanmap::mapstore

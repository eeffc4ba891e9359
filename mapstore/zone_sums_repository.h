// The zone_mission_sums table: per zone, mission and slot, the zone's share of the mission's
// observed-seconds and person-seconds layers (maps/zone_presence.h) and when it was seen, so that
// evaluation reads a few rows per mission rather than the mission's tiles; and zone_moments: per
// zone, the sums of those rows' samples its presence models are fitted from
// (maps/presence_moments.h), and zone_slot_sums: per zone and slot its share of the slot
// aggregates (maps::ZoneSlotSums), so that planning reads neither rows nor tiles. zone_sums_pending
// lists the sites whose rows or moments are not filled yet (stored before the tables existed).
// mapstore-internal.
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

class Database;

class ZoneSumsRepository {
 public:
  explicit ZoneSumsRepository(Database& db) : db_(db) {}

  // Replaces the mission's rows, of every zone, by `sums`.
  void ReplaceMission(const std::string& mission_id,
                      const std::vector<maps::ZoneMissionSums>& sums);
  // Adds rows for the mission (of zones it has none of).
  void Insert(const std::string& mission_id, const std::vector<maps::ZoneMissionSums>& sums);
  // Drops the zone's rows of every mission of the site.
  void DeleteZone(const std::string& site_id, const std::string& zone);
  // The mission's rows, of every zone.
  std::vector<maps::ZoneMissionSums> ReadMission(const std::string& mission_id);
  // The site's rows by zone name, each zone's by mission id and slot.
  std::map<std::string, std::vector<MissionZoneSums>> Read(const std::string& site_id);

  // The site's zones' moments by zone name (zones without rows have none).
  std::map<std::string, maps::PresenceMoments> ReadMoments(const std::string& site_id);
  void WriteMoments(const std::string& site_id, const std::string& zone,
                    const maps::PresenceMoments& moments);
  void DeleteMoments(const std::string& site_id, const std::string& zone);

  // zone_slot_sums: the zone's share of a slot's aggregates; empty sums delete the row.
  void WriteSlotSums(const std::string& site_id, const std::string& zone, int slot,
                     const maps::ZoneSlotSums& sums);
  // The site's rows by zone name, each zone's by slot.
  std::map<std::string, std::map<int, maps::ZoneSlotSums>> ReadSlotSums(const std::string& site_id);
  void DeleteSlotSums(const std::string& site_id, const std::string& zone);

  std::vector<std::string> PendingSites();
  bool IsPending(const std::string& site_id);
  void ClearPending(const std::string& site_id);

 private:
  Database& db_;
};

}  // namespace cleanmap::mapstore

// The missions table: one row per mission (site, robot, span, ended), the counts a mission
// summary shows and the first and last sample times EndMission derives a span from.
// mapstore-internal.
//
// Like every repository here, it only runs SQL: the caller (MapStore) holds its mutex and, for
// writes, an open Transaction; it never locks, opens transactions or calls another repository.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "maps/mission_data.h"
#include "mapstore/map_store.h"

namespace cleanmap::mapstore {

class Database;

// Throws InvalidInput if the mission ends before it starts or spans more than 48 h.
void ValidateSpan(const maps::Mission& m);
// Throws Conflict once the mission has ended: its data changes only by re-importing it.
void RequireOpen(const maps::Mission& m);

class MissionRepository {
 public:
  explicit MissionRepository(Database& db) : db_(db) {}

  // Inserts the row, or updates robot, span and ended of an existing one (never its site).
  void Upsert(const maps::Mission& m);
  std::optional<maps::Mission> Find(const std::string& id);
  maps::Mission Get(const std::string& id);                     // NotFound
  std::vector<maps::Mission> List(const std::string& site_id);  // by start_t, id
  // The site's ended missions whose spans overlap the open interval (from, to), by start_t, id;
  // not those whose raw data was deleted (they are never computed again).
  std::vector<maps::Mission> EndedOverlapping(const std::string& site_id, double from, double to);
  // The ids of missions that ended before t and still have their raw data, by id.
  std::vector<std::string> EndedBeforeWithRawData(double t);
  // When the mission's trajectories and detections were deleted (retention), if they were.
  std::optional<double> RawDeletedAt(const std::string& id);
  void SetRawDeletedAt(const std::string& id, std::optional<double> t);
  // Whether mission `id` exists at `site_id`; Conflict if it belongs to another site.
  bool ExistsAtSite(const std::string& id, const std::string& site_id);

  // The mission (NotFound) and its stored tracks, track points, detections and floor objects.
  // pose_count and dirt_observation_count stay 0: they count samples after de-duplication,
  // which only reading them does.
  MissionSummary Summary(const std::string& id);

 private:
  Database& db_;
};

}  // namespace cleanmap::mapstore

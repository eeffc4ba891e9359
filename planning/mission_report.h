// What one mission did and found, from what the store holds of it: duration, path, the area
// its cleaning deck swept (and what each zone missed), dirt spots (connected dirty cells of its
// median dirt layer), floor objects met (sightings merged), people met and how close they came,
// and the site's figures over the 30 days up to the mission's end.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "maps/tiled_layer.h"
#include "mapstore/map_store.h"

namespace cleanmap::planning {

struct MissionReportConfig {
  double deck_width_m = 0.7;     // the swept strip under the robot
  double object_merge_m = 0.3;   // sightings this close are one object
  double max_pose_gap_s = 10.0;  // a longer gap between poses is not driven
  double rolling_days = 30.0;
};

struct DirtSpot {
  double x = 0, y = 0;  // centroid, map frame
  double area_m2 = 0;
  double score = 0;  // mean median score of its cells
  int cells = 0;
};

struct ObjectMet {
  double x = 0, y = 0, width = 0, length = 0, height = 0;  // the largest sighting's size
  int sightings = 0;
  double first_t = 0;
};

struct ZoneCoverage {
  std::string zone;
  double area_m2 = 0, covered_m2 = 0, missed_m2 = 0;
};

struct RollingFigures {
  int missions = 0;
  double covered_m2 = 0;  // summed over the missions (overlaps count again)
  int dirt_spots = 0;
  int people_met = 0;
};

struct MissionReport {
  mapstore::MissionSummary summary;
  double duration_s = 0, path_length_m = 0, covered_m2 = 0;
  maps::TiledLayer coverage{std::numeric_limits<double>::quiet_NaN()};  // 1 swept
  std::vector<ZoneCoverage> zones;
  std::vector<DirtSpot> dirt_spots;
  std::vector<ObjectMet> objects;
  int people_met = 0;
  double closest_approach_m = std::numeric_limits<double>::quiet_NaN();  // NaN: nobody met
  RollingFigures rolling;
};

// NotFound for an unknown mission.
MissionReport BuildMissionReport(mapstore::MapStore& store, const std::string& mission_id,
                                 const MissionReportConfig& config = {});

}  // namespace cleanmap::planning

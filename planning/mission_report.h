// What one mission did and found, from what the store holds of it: duration, path, the area
// its cleaning deck swept (and what each zone missed), dirt spots (dirty cells of its dirt layer
// grouped into spills), floor objects met (sightings merged), people met and how close they came,
// and the site's figures over the 30 days up to the mission's end.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "geometry/pose.h"
#include "maps/mission_data.h"
#include "maps/tiled_layer.h"
#include "mapstore/map_store.h"

namespace cleanmap::planning {

struct MissionReportConfig {
  double deck_width_m = 0.7;     // the swept strip under the robot
  double object_merge_m = 0.3;   // sightings this close are one object
  double max_pose_gap_s = 10.0;  // a longer gap between poses is not driven
  double rolling_days = 30.0;
  // A person counts as met who came this close to the robot. The 3D lidar tracks people out to
  // 20 m, most of whom the robot never came near; the people layer's scoring counts the people
  // in sight within the same 10 m.
  double met_range_m = 10.0;
  // Dirt spots: dirty cells this close (edge to edge) are one spot, a spill with a clean cell in
  // it is still one spill; spots smaller than min_spot_m2 are left out; the largest max_spots are
  // listed, numbered by size.
  double spot_merge_m = 0.2;
  double min_spot_m2 = 0.04;
  int max_spots = 20;
};

struct DirtSpot {
  int number = 0;       // 1 = the largest
  double x = 0, y = 0;  // centroid of its cells, map frame
  double area_m2 = 0;   // of its dirty cells
  int cells = 0;
  std::string zone;  // the first of the site's zones (by name) its centroid is in; "" if none
};

struct ObjectMet {
  double x = 0, y = 0, width = 0, length = 0, height = 0;  // the largest sighting's size
  int sightings = 0;
  double first_t = 0;
};

struct ZoneCoverage {
  std::string zone;
  double area_m2 = 0, covered_m2 = 0, missed_m2 = 0;
  std::vector<geometry::Position> polygon;  // to draw it on the report's maps
};

struct RollingFigures {
  int missions = 0;
  double covered_m2 = 0;  // summed over the missions (overlaps count again)
  int dirt_spots = 0;
  int people_met = 0;
};

struct MissionReport {
  mapstore::MissionSummary summary;
  maps::Site site;  // the mission's: its name, time zone and cell size
  double duration_s = 0, path_length_m = 0, covered_m2 = 0;
  maps::TiledLayer coverage{std::numeric_limits<double>::quiet_NaN()};  // 1 swept
  std::vector<ZoneCoverage> zones;
  std::vector<DirtSpot> dirt_spots;  // the largest, at most max_spots
  int dirt_spots_total = 0;          // of min_spot_m2 or more, listed or not
  double dirt_area_m2 = 0;           // of all of them
  std::vector<ObjectMet> objects;
  int people_met = 0;
  double met_range_m = 0;  // the config's, to say what "met" means
  double closest_approach_m = std::numeric_limits<double>::quiet_NaN();  // NaN: nobody met
  RollingFigures rolling;
};

// NotFound for an unknown mission.
MissionReport BuildMissionReport(mapstore::MapStore& store, const std::string& mission_id,
                                 const MissionReportConfig& config = {});

}  // namespace cleanmap::planning

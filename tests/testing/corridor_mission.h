// A small mission for the map store's and planning's tests: a Rome shopping-mall site and two
// people walking across a corridor while the robot watches.
#pragma once

#include <string>

#include "common/time_format.h"
#include "maps/mission_data.h"

namespace cleanmap::testing {

inline maps::Site RomeMall() {
  maps::Site s;
  s.id = "mall";
  s.name = "Shopping mall";
  s.timezone = "Europe/Rome";
  return s;
}

// Two people walking across a corridor on Monday 2026-12-07 around 10:00 Rome (09:00Z), or as
// many weeks later (the same slot; missions at the same time would be robots there together).
inline maps::MissionData CorridorMission(const std::string& id, int weeks_later = 0) {
  maps::MissionData data;
  data.mission.id = id;
  data.mission.site_id = "mall";
  data.mission.robot = "flobot-1";
  const double t0 = ParseRfc3339("2026-12-07T09:10:00Z").value() + weeks_later * 7 * 86400.0;
  for (int k = 0; k <= 600; ++k) data.poses.push_back({t0 + k, 0.0, 0.0, 0.0});
  maps::Track a{"a", {}}, b{"b", {}};
  for (int k = 0; k <= 50; ++k) {
    a.points.push_back({t0 + 100 + 0.4 * k, -5.0 + 0.2 * k, 1.05});
    b.points.push_back({t0 + 200 + 0.4 * k, -5.0 + 0.2 * k, 1.05});
  }
  data.tracks = {a, b};
  // A cell seen 3 times dirty, one seen once dirty among 3 (a highlight).
  for (int k = 0; k < 3; ++k) {
    data.dirt.push_back({t0 + 10 + k, 2.05, 2.05, 9.0, true});
    data.dirt.push_back({t0 + 10 + k, 2.25, 2.05, k == 1 ? 9.0 : 1.0, k == 1});
  }
  return data;
}

}  // namespace cleanmap::testing

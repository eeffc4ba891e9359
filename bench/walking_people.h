// People for the planning benchmarks: walkers in a 60 x 40 m hall centred on the origin, at
// 1 m/s (a point every 2 s) with slowly turning headings, bouncing off its walls.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "maps/mission_data.h"

namespace cleanmap::bench {

// Adds `people` walkers over [t0, t1] to `mission`'s tracks.
inline void AddWalkingPeople(int people, double t0, double t1, std::mt19937& rng,
                             maps::MissionData& mission) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int p = 0; p < people; ++p) {
    maps::Track track{"p" + std::to_string(p), {}};
    double x = u(rng) * 60 - 30, y = u(rng) * 40 - 20, heading = u(rng) * 2 * M_PI;
    for (double t = t0; t <= t1; t += 2) {
      track.points.push_back({t, x, y});
      x = std::clamp(x + 2.0 * std::cos(heading), -30.0, 30.0);
      y = std::clamp(y + 2.0 * std::sin(heading), -20.0, 20.0);
      heading += 0.3 * (u(rng) - 0.5);
    }
    mission.tracks.push_back(std::move(track));
  }
}

}  // namespace cleanmap::bench

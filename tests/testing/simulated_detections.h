// Detections generated from real ground-truth trajectories, for tracker tests and benchmarks:
// every annotated position becomes a detection with Gaussian noise, some are missed, and clutter
// (false detections) is scattered uniformly over the scene.
#pragma once

#include <Eigen/Core>
#include <map>
#include <random>
#include <vector>

#include "mapstore/types.h"
#include "perception/tracking/clear_mot.h"

namespace cleanmap::testing {

struct DetectionNoise {
  double sigma = 0.05;             // metres
  double miss_rate = 0.1;          // share of true detections dropped
  double clutter_per_frame = 0.5;  // mean false detections per frame
  unsigned seed = 1;
};

struct SimulatedSequence {
  perception::MotFrames truth;                                // by time
  std::map<double, std::vector<Eigen::Vector2d>> detections;  // by time
};

inline SimulatedSequence SimulateDetections(const std::vector<maps::Track>& tracks,
                                            const DetectionNoise& noise) {
  SimulatedSequence out;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (size_t k = 0; k < tracks.size(); ++k) {
    for (const auto& p : tracks[k].points) {
      out.truth[p.t].push_back({static_cast<int>(k), p.x, p.y});
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
      y1 = std::max(y1, p.y);
    }
  }
  std::mt19937 rng(noise.seed);
  std::normal_distribution<double> n(0.0, noise.sigma);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::poisson_distribution<int> clutter(noise.clutter_per_frame);
  for (const auto& [t, objects] : out.truth) {
    auto& z = out.detections[t];
    for (const auto& o : objects) {
      if (u(rng) < noise.miss_rate) continue;
      z.emplace_back(o.x + n(rng), o.y + n(rng));
    }
    for (int c = clutter(rng); c > 0; --c) {
      z.emplace_back(x0 + (x1 - x0) * u(rng), y0 + (y1 - y0) * u(rng));
    }
  }
  return out;
}

}  // namespace cleanmap::testing

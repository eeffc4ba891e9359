// The people tracker: time per update (one detector frame) with 50 people tracked and three
// detectors (a 10 Hz cartesian lidar, a 10 Hz polar leg detector and a 5 Hz cartesian RGB-D
// detector) for each filter; and MOTA on the real UCY zara01 trajectories with simulated
// detections. Target (issue 5): <= 1 ms per update on one core.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "missionlog/mission_files.h"
#include "perception/tracking/clear_mot.h"
#include "perception/tracking/people_tracker.h"
#include "tests/testing/simulated_detections.h"

namespace cleanmap::perception {
namespace {

void BM_TrackerUpdate50People3Detectors(benchmark::State& state) {
  TrackerConfig config;
  config.filter = static_cast<FilterKind>(state.range(0));
  config.detectors = {{"lidar", ObservationModel::kCartesian, {0.08, 0.08}},
                      {"legs", ObservationModel::kPolar, {0.05, 0.02}},
                      {"rgbd", ObservationModel::kCartesian, {0.1, 0.1}}};
  PeopleTracker tracker(config);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 0.05);
  const Eigen::Vector3d sensor(0, 0, 0);
  auto position = [](int p, double t) {
    return Eigen::Vector2d(4.0 * (p % 10) - 18 + 0.6 * std::cos(0.2 * t + p),
                           4.0 * (p / 10) - 8 + 0.6 * std::sin(0.2 * t + p));
  };
  double t = 0;
  int step = 0;
  auto frame = [&](const std::string& detector) {
    std::vector<Eigen::Vector2d> z;
    for (int p = 0; p < 50; ++p) {
      const Eigen::Vector2d q = position(p, t) + Eigen::Vector2d(n(rng), n(rng));
      z.push_back(detector == "legs" ? Eigen::Vector2d(q.norm(), std::atan2(q.y(), q.x())) : q);
    }
    tracker.Process(detector, t, z, sensor);
  };
  for (int warm = 0; warm < 30; ++warm, t += 0.1) frame("lidar");  // 50 tracks up
  for (auto _ : state) {
    const int k = step++ % 4;
    const std::string detector = k == 0 || k == 2 ? "lidar" : k == 1 ? "legs" : "rgbd";
    frame(detector);
    t += 0.05;
  }
  state.counters["tracks"] = static_cast<double>(tracker.live_tracks().size());
}
BENCHMARK(BM_TrackerUpdate50People3Detectors)
    ->Arg(int(FilterKind::kUkf))
    ->Arg(int(FilterKind::kEkf))
    ->Arg(int(FilterKind::kParticle))
    ->Unit(benchmark::kMicrosecond);

void BM_MotaOnUcyZara01(benchmark::State& state) {
  const auto tracks =
      missionlog::ReadObsmat("../shared/data/trajectories/ucy/zara01/obsmat.txt", 0.0, 1.0 / 25.0);
  const auto seq = testing::SimulateDetections(tracks, testing::DetectionNoise{});
  ClearMot score;
  for (auto _ : state) {
    TrackerConfig config;
    config.detectors[0].noise_std = {0.05, 0.05};
    config.detectors[0].seq_size = 2;
    PeopleTracker tracker(config);
    MotFrames hypotheses;
    for (const auto& [t, z] : seq.detections) {
      tracker.Process("default", t, z);
      for (const auto& track : tracker.live_tracks()) {
        if (track.last_update == t)
          hypotheses[t].push_back({track.id, track.state(0), track.state(2)});
      }
    }
    score = ScoreClearMot(seq.truth, hypotheses, 0.5);
  }
  state.counters["MOTA"] = score.mota();
  state.counters["MOTP_m"] = score.motp();
  state.counters["id_switches"] = score.identity_switches;
}
BENCHMARK(BM_MotaOnUcyZara01)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace cleanmap::perception

BENCHMARK_MAIN();

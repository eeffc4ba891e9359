// Trajectory points per second through the map store, on one core:
//   BM_AccumulateInMemory  rasterising tracks into the per-slot human layers (no I/O);
//   BM_ImportCommitted     a whole mission imported and committed to SQLite (fsync on commit);
//   BM_StreamedCommitted   the live path: track batches appended, then the mission ended.
// Targets (issue 2): >= 1,000,000 points/s in memory, >= 200,000 points/s committed.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <random>

#include "common/time_format.h"
#include "maps/human_layers.h"
#include "mapstore/map_store.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::mapstore {
namespace {

// People walking at about 1.3 m/s through a 60 x 40 m hall, sampled every 0.4 s (the ETH/UCY
// annotation rate), for an hour starting at 09:30 so tracks cross a slot boundary.
std::vector<maps::Track> WalkingCrowd(int people, int samples, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> turn(0.0, 0.15);
  const double t0 = ParseRfc3339("2026-12-07T09:30:00Z").value();
  std::vector<maps::Track> tracks;
  for (int p = 0; p < people; ++p) {
    maps::Track track{"p" + std::to_string(p), {}};
    double x = uniform(rng) * 60 - 30, y = uniform(rng) * 40 - 20;
    double heading = uniform(rng) * 2 * M_PI, t = t0 + uniform(rng) * 3600;
    for (int k = 0; k < samples; ++k) {
      track.points.push_back({t, x, y});
      heading += turn(rng);
      x += 0.52 * std::cos(heading);
      y += 0.52 * std::sin(heading);
      if (std::abs(x) > 30) heading = M_PI - heading;
      if (std::abs(y) > 20) heading = -heading;
      t += 0.4;
    }
    tracks.push_back(std::move(track));
  }
  return tracks;
}

std::vector<maps::Pose> RobotSweep(double t0, double seconds) {
  std::vector<maps::Pose> poses;
  for (int k = 0; k <= static_cast<int>(seconds * 10); ++k) {
    const double s = k * 0.1;
    poses.push_back({t0 + s, std::fmod(s * 0.5, 60.0) - 30.0, 10 * std::sin(s / 60.0), 0.0});
  }
  return poses;
}

int64_t CountPoints(const std::vector<maps::Track>& tracks) {
  int64_t n = 0;
  for (const auto& t : tracks) n += static_cast<int64_t>(t.points.size());
  return n;
}

void BM_AccumulateInMemory(benchmark::State& state) {
  const auto tracks = WalkingCrowd(static_cast<int>(state.range(0)), 500, 1);
  const maps::SlotScheme slots("Europe/Rome", 60);
  for (auto _ : state) {
    maps::HumanLayerAccumulator acc(geometry::GridGeometry(0.2), slots, maps::HumanLayerConfig{});
    for (const auto& t : tracks) acc.AddTrack(t.points);
    benchmark::DoNotOptimize(acc.layers().size());
  }
  state.SetItemsProcessed(state.iterations() * CountPoints(tracks));
  state.SetLabel("points");
}
BENCHMARK(BM_AccumulateInMemory)->Arg(200)->Arg(2000)->Unit(benchmark::kMillisecond);

// A fresh store with one site, in a folder removed afterwards.
struct BenchStore {
  testing::TempDir dir{"bench"};
  MapStore store{Config(dir.File("bench.db"))};
  BenchStore() { store.CreateSite({"hall", "hall", "Europe/Rome", 0.2, 60}); }
  static MapStoreConfig Config(const std::string& path) {
    MapStoreConfig config;
    config.path = path;
    return config;
  }
};

void BM_ImportCommitted(benchmark::State& state) {
  const auto tracks = WalkingCrowd(static_cast<int>(state.range(0)), 500, 2);
  maps::MissionData data;
  data.mission.site_id = "hall";
  data.tracks = tracks;
  data.poses = RobotSweep(ParseRfc3339("2026-12-07T09:30:00Z").value(), 3600);
  BenchStore bench;
  MapStore& store = bench.store;
  int mission = 0;
  for (auto _ : state) {
    data.mission.id = "m" + std::to_string(mission++);
    store.ImportMission(data);
  }
  state.SetItemsProcessed(state.iterations() * CountPoints(tracks));
}
BENCHMARK(BM_ImportCommitted)->Arg(200)->Arg(2000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StreamedCommitted(benchmark::State& state) {
  // 2000 people, sent as the tracker would: batches of 100 tracks, then EndMission.
  const auto tracks = WalkingCrowd(2000, 500, 3);
  BenchStore bench;
  MapStore& store = bench.store;
  int mission = 0;
  for (auto _ : state) {
    maps::Mission m;
    m.id = "s" + std::to_string(mission++);
    m.site_id = "hall";
    store.CreateMission(m);
    for (size_t k = 0; k < tracks.size(); k += 100) {
      const size_t n = std::min<size_t>(100, tracks.size() - k);
      store.AddTracks(m.id, std::span<const maps::Track>(tracks.data() + k, n));
    }
    store.EndMission(m.id);
  }
  state.SetItemsProcessed(state.iterations() * CountPoints(tracks));
}
BENCHMARK(BM_StreamedCommitted)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace cleanmap::mapstore

BENCHMARK_MAIN();

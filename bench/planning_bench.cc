// Planning latency on a site with two weeks of missions (4 a day, 20 minutes, 30 people walking a
// 60 x 40 m hall, the robot watching all of it):
//   BM_WhenToCleanWeek  when-to-clean over a 7-day window (15-minute steps, 30-minute cleaning)
//                       for a 400 m2 zone, by the slot histogram (arg 0) or FreMEn (arg 1);
//   BM_BuildSiteModel   the per-data-version model the queries run on (zones, slot layers,
//                       per-mission samples, model choice);
//   BM_PlanDay          a day's schedule for 4 zones;
//   BM_BuildCellSpectra the cells' FreMEn models of the whole hall from its slot layers, orders
//                       chosen leaving each slot out (once per data version);
//   BM_PredictCellPresence  expected people per 0.2 m cell of the whole hall at an instant from
//                       built spectra: what ?at= on the presence layer costs;
//   BM_MissionReport    one mission's report (JSON figures, with the site's last 30 days: every
//                       other mission's coverage, dirt and people are read too).
// Target (issue 8): when-to-clean <= 20 ms.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>

#include "bench/walking_people.h"
#include "common/time_format.h"
#include "mapstore/map_store.h"
#include "planning/cell_presence_layers.h"
#include "planning/mission_report.h"
#include "planning/planner.h"
#include "planning/schedule.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::mapstore {
namespace {

struct Fixture {
  testing::TempDir dir{"planning_bench"};
  std::unique_ptr<MapStore> store;
  Fixture() {
    MapStoreConfig config;
    config.path = dir.File("map.db");
    config.synchronous_full = false;
    config.human.footprint_radius_m = 40;
    store = std::make_unique<MapStore>(config);
    store->CreateSite({"hall", "hall", "Europe/Rome", 0.2, 60});
    for (int z = 0; z < 4; ++z) {  // 20 x 20 m zones
      const double x0 = -30 + 15 * z;
      store->PutZone(
          "hall", {"z" + std::to_string(z), {{x0, -10}, {x0 + 20, -10}, {x0 + 20, 10}, {x0, 10}}});
    }
    std::mt19937 rng(1);
    const double monday = *ParseRfc3339("2026-12-06T23:00:00Z");
    int n = 0;
    for (int d = 0; d < 14; ++d) {
      for (double h : {8.0, 11.0, 14.0, 18.0}) {
        const double t0 = monday + d * 86400 + h * 3600, t1 = t0 + 1200;
        maps::MissionData m;
        m.mission = {"m" + std::to_string(n++), "hall", "r", t0, t1, true};
        for (double t = t0; t <= t1; t += 5) m.poses.push_back({t, 0, 0, 0});
        const int people = static_cast<int>(10 + 20 * std::sin(M_PI * (h - 6) / 14));
        bench::AddWalkingPeople(people, t0, t1, rng, m);
        store->ImportMission(m);
      }
    }
  }
};

Fixture& Shared() {
  static Fixture f;
  return f;
}

void BM_WhenToCleanWeek(benchmark::State& state) {
  planning::SiteModel model = planning::BuildSiteModel(*Shared().store, "hall");
  for (auto& z : model.zones) {
    z.presence_model = state.range(0) == 0 ? planning::PresenceModel::kHistogram
                                           : planning::PresenceModel::kFremen;
  }
  planning::CleaningWindowQuery q;
  q.zone = "z1";
  q.from = *ParseRfc3339("2026-12-21T00:00:00Z");
  q.to = q.from + 7 * 86400;
  q.duration_s = 1800;
  q.step_s = 900;
  for (auto _ : state) benchmark::DoNotOptimize(planning::WhenToClean(model, q));
  state.SetLabel(std::string(ToString(model.zones[1].presence_model)) + ", 400 m2, " +
                 std::to_string(model.zones[1].cell_count) + " cells, 672 candidate starts");
}
BENCHMARK(BM_WhenToCleanWeek)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_BuildSiteModel(benchmark::State& state) {
  Fixture& f = Shared();
  for (auto _ : state) benchmark::DoNotOptimize(planning::BuildSiteModel(*f.store, "hall"));
  state.SetLabel("4 zones, 56 missions");
}
BENCHMARK(BM_BuildSiteModel)->Unit(benchmark::kMillisecond);

void BM_PlanDay(benchmark::State& state) {
  const planning::SiteModel model = planning::BuildSiteModel(*Shared().store, "hall");
  planning::ScheduleRequest q;
  q.date = *maps::ParseLocalDate("2026-12-21");
  for (auto _ : state)
    benchmark::DoNotOptimize(planning::PlanDay(model, planning::CleaningRules{}, q));
  state.SetLabel("4 zones x 30 min, 15-minute steps");
}
BENCHMARK(BM_PlanDay)->Unit(benchmark::kMillisecond);

void BM_BuildCellSpectra(benchmark::State& state) {
  Fixture& f = Shared();
  size_t cells = 0;
  for (auto _ : state) {
    const auto spectra = planning::CellPresenceLayers(*f.store).BuildCellSpectra("hall");
    cells = 0;
    for (const auto& [t, tile] : spectra) {
      for (int o = 0; o < geometry::kCellsPerTile; ++o) cells += tile.Observed(o);
    }
  }
  state.SetLabel(std::to_string(cells) + " cells");
}
BENCHMARK(BM_BuildCellSpectra)->Unit(benchmark::kMillisecond);

void BM_PredictCellPresence(benchmark::State& state) {
  Fixture& f = Shared();
  const LayerSelector at = LayerSelector::At(*ParseRfc3339("2026-12-15T12:30:00Z"));
  planning::CellPresenceLayers presence(*f.store);
  presence.Query("hall", maps::LayerName::kPresence, at);  // builds the spectra
  for (auto _ : state) {
    benchmark::DoNotOptimize(presence.Query("hall", maps::LayerName::kPresence, at));
  }
}
BENCHMARK(BM_PredictCellPresence)->Unit(benchmark::kMillisecond);

void BM_MissionReport(benchmark::State& state) {
  Fixture& f = Shared();
  for (auto _ : state) benchmark::DoNotOptimize(planning::BuildMissionReport(*f.store, "m55"));
  state.SetLabel("the 56th mission, 55 others in its 30 days");
}
BENCHMARK(BM_MissionReport)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cleanmap::mapstore

BENCHMARK_MAIN();

// What a site's history costs (issue 21): one 60 x 40 m hall, four 20 x 20 m zones, 3 missions a
// day (08:00, 13:00, 18:00 local) of 20 minutes with 30 people walking, imported one by one as
// `cleanmap import` does. At each checkpoint (default 50, 200, 1000 and 3000 missions stored) it
// prints, on this one thread:
//   mission end   storing the next mission (its layers and slot aggregates, one transaction);
//   model build   the site model the planning answers run on, rebuilt after every mission end;
//   first / warm  when-to-clean over 7 days (zone z1, 30 minutes, 15-minute steps), where-to-clean
//                 and a day's schedule: first is the build plus the answer, warm the answer alone;
//   presence      `layers/presence?at=` first after a mission end (the cells' spectra built) and
//                 warm;
//   RSS           the process's resident memory after the checkpoint's answers;
//   zone put      putting a new zone (its rows, sums and moments made from every mission), the
//                 one write whose cost grows with history; the zone is deleted again after.
//   build/bench/history_bench [MISSIONS...]    (taskset -c 1 for one core)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench/walking_people.h"
#include "maps/local_time.h"
#include "mapstore/map_store.h"
#include "planning/cell_presence_layers.h"
#include "planning/planner.h"
#include "planning/schedule.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kMonday = 1796598000;  // 2026-12-07 00:00 Europe/Rome
constexpr double kHours[] = {8.0, 13.0, 18.0};

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The median of `runs` timings of f, in milliseconds.
double MedianMs(int runs, const std::function<void()>& f) {
  std::vector<double> ms;
  for (int k = 0; k < runs; ++k) {
    const auto start = Clock::now();
    f();
    ms.push_back(MsSince(start));
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

double RssMib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return -1;
}

// Mission n: 20 minutes at the n % 3-th hour of day n / 3, the robot at the hall's centre seeing
// all of it, 30 people walking at 1 m/s with slowly turning headings.
maps::MissionData Mission(int n, std::mt19937& rng) {
  // On the site's clocks: across summer time the missions stay in the same slots.
  const maps::LocalDate day = maps::AddDays(maps::LocalDateAt("Europe/Rome", kMonday), n / 3);
  const double t0 = maps::LocalToUtc("Europe/Rome", day, kHours[n % 3] * 3600.0), t1 = t0 + 1200.0;
  maps::MissionData m;
  m.mission = {"m" + std::to_string(n), "hall", "robot", t0, t1, true};
  for (double t = t0; t <= t1; t += 5) m.poses.push_back({t, 0, 0, 0});
  bench::AddWalkingPeople(30, t0, t1, rng, m);
  return m;
}

std::unique_ptr<mapstore::MapStore> Hall(const std::string& path) {
  mapstore::MapStoreConfig config;
  config.path = path;
  config.human.footprint_radius_m = 40;  // the robot sees the whole hall
  auto store = std::make_unique<mapstore::MapStore>(config);
  store->CreateSite({"hall", "hall", "Europe/Rome", 0.2, 60});
  for (int z = 0; z < 4; ++z) {
    const double x0 = -30 + 15 * z;
    store->PutZone("hall",
                   {"z" + std::to_string(z), {{x0, -10}, {x0 + 20, -10}, {x0 + 20, 10}, {x0, 10}}});
  }
  return store;
}

struct Checkpoint {
  int missions = 0;
  double mean_import_ms = 0, mission_end_ms = 0, build_ms = 0;
  double when_ms = 0, where_ms = 0, schedule_ms = 0;
  double presence_first_ms = 0, presence_warm_ms = 0, rss_mib = 0, zone_put_ms = 0;
};

// The answers after the mission end that made `c.missions` (the day after the last mission).
void MeasureAnswers(mapstore::MapStore& store, int missions, Checkpoint& c) {
  const double next_day = kMonday + (missions / 3 + 1) * 86400.0;
  auto start = Clock::now();
  const planning::SiteModel model = planning::BuildSiteModel(store, "hall");
  c.build_ms = MsSince(start);
  planning::CleaningWindowQuery q;
  q.zone = "z1";
  q.from = next_day;
  q.to = next_day + 7 * 86400.0;
  q.duration_s = 1800;
  q.step_s = 900;
  c.when_ms = MedianMs(5, [&] { planning::WhenToClean(model, q); });
  c.where_ms = MedianMs(5, [&] { planning::WhereToClean(model, next_day + 10 * 3600, 1800); });
  planning::ScheduleRequest day;
  day.date = maps::LocalDateAt("Europe/Rome", next_day);
  c.schedule_ms = MedianMs(5, [&] { planning::PlanDay(model, planning::CleaningRules{}, day); });
  const mapstore::LayerSelector at = mapstore::LayerSelector::At(next_day + 12 * 3600);
  planning::CellPresenceLayers presence(store);
  start = Clock::now();
  presence.Query("hall", maps::LayerName::kPresence, at);
  c.presence_first_ms = MsSince(start);
  c.presence_warm_ms = MedianMs(5, [&] { presence.Query("hall", maps::LayerName::kPresence, at); });
  c.rss_mib = RssMib();
  start = Clock::now();
  store.PutZone("hall", {"probe", {{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}});
  c.zone_put_ms = MsSince(start);
  store.DeleteZone("hall", "probe");
}

void Print(const Checkpoint& c) {
  std::printf(
      "%8d %10.1f %11.1f %11.1f | %9.1f %8.3f | %9.1f %8.3f | %9.1f %8.3f | %9.0f %8.1f | %7.0f | "
      "%8.0f\n",
      c.missions, c.mean_import_ms, c.mission_end_ms, c.build_ms, c.build_ms + c.when_ms, c.when_ms,
      c.build_ms + c.where_ms, c.where_ms, c.build_ms + c.schedule_ms, c.schedule_ms,
      c.presence_first_ms, c.presence_warm_ms, c.rss_mib, c.zone_put_ms);
  std::fflush(stdout);
}

int Run(std::vector<int> checkpoints) {
  std::sort(checkpoints.begin(), checkpoints.end());
  testing::TempDir dir{"history_bench"};
  auto store = Hall(dir.File("map.db"));
  std::mt19937 rng(1);
  std::printf("%8s %10s %11s %11s | %18s | %18s | %18s | %18s | %7s | %8s\n", "missions",
              "import ms", "end ms", "build ms", "when first/warm", "where first/warm",
              "schedule first/warm", "presence first/warm", "RSS MiB", "zone put ms");
  int stored = 0;
  for (const int target : checkpoints) {
    Checkpoint c;
    const int from = stored;
    const auto start = Clock::now();
    for (; stored < target - 1; ++stored) store->ImportMission(Mission(stored, rng));
    c.mean_import_ms = stored > from ? MsSince(start) / (stored - from) : 0.0;
    const maps::MissionData last = Mission(stored++, rng);  // the mission end measured
    const auto end = Clock::now();
    store->ImportMission(last);
    c.mission_end_ms = MsSince(end);
    c.missions = stored;
    MeasureAnswers(*store, stored, c);
    Print(c);
  }
  return 0;
}

}  // namespace
}  // namespace cleanmap

int main(int argc, char** argv) {
  std::vector<int> checkpoints;
  for (int k = 1; k < argc; ++k) checkpoints.push_back(std::max(1, std::atoi(argv[k])));
  if (checkpoints.empty()) checkpoints = {50, 200, 1000, 3000};
  return cleanmap::Run(checkpoints);
}

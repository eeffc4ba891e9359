// Several robots at one site at the same time (issue 21): what they saw together counts once.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "common/time_format.h"
#include "mapstore/map_store.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/test_database.h"

namespace cleanmap::mapstore {
namespace {

constexpr double kRadius = 10.0;  // the robots' footprint
constexpr double kDuration = 600.0;
constexpr double kStep = 0.2;  // trackers' rate

struct Walker {
  std::vector<maps::TrackPoint> path;  // every kStep over the mission
};

// A crowd of `people` walking at ~1 m/s in a 40 x 24 m hall, turning slowly.
std::vector<Walker> Crowd(int people, double t0, std::mt19937& rng) {
  std::uniform_real_distribution<double> x(-20, 20), y(-12, 12), heading(0, 2 * M_PI);
  std::normal_distribution<double> turn(0.0, 0.1);
  std::vector<Walker> crowd(static_cast<size_t>(people));
  for (Walker& w : crowd) {
    double px = x(rng), py = y(rng), h = heading(rng);
    for (double t = t0; t <= t0 + kDuration + 1e-9; t += kStep) {
      w.path.push_back({t, px, py});
      h += turn(rng);
      px += std::cos(h) * kStep;
      py += std::sin(h) * kStep;
      if (std::abs(px) > 20) h = M_PI - h;  // bounce off the walls
      if (std::abs(py) > 12) h = -h;
      px = std::clamp(px, -20.0, 20.0);
      py = std::clamp(py, -12.0, 12.0);
    }
  }
  return crowd;
}

// The robot's position at t: across the hall along y = lane, from x = from to x = -from.
maps::TrackPoint RobotAt(double t0, double t, double lane, double from) {
  const double f = (t - t0) / kDuration;
  return {t, from + (-2 * from) * f, lane};
}

bool Sees(const maps::TrackPoint& robot, const maps::TrackPoint& p) {
  return std::hypot(p.x - robot.x, p.y - robot.y) <= kRadius;
}

// What one robot recorded: its poses and, with its tracker's noise, one track per stretch of a
// walker inside its footprint.
maps::MissionData Robot(const std::string& id, double t0, double lane, double from,
                        const std::vector<Walker>& crowd, std::mt19937& rng) {
  maps::MissionData m;
  m.mission = {id, "hall", id, t0, t0 + kDuration, true};
  for (double t = t0; t <= t0 + kDuration + 1e-9; t += kStep) {
    const maps::TrackPoint r = RobotAt(t0, t, lane, from);
    m.poses.push_back({t, r.x, r.y, 0.0});
  }
  std::normal_distribution<double> noise(0.0, 0.05);
  int tracks = 0;
  for (const Walker& w : crowd) {
    maps::Track current{"", {}};
    for (const maps::TrackPoint& p : w.path) {
      if (Sees(RobotAt(t0, p.t, lane, from), p)) {
        if (current.points.empty()) current.id = id + "-" + std::to_string(tracks++);
        current.points.push_back({p.t, p.x + noise(rng), p.y + noise(rng)});
      } else if (!current.points.empty()) {
        m.tracks.push_back(std::move(current));
        current = {"", {}};
      }
    }
    if (!current.points.empty()) m.tracks.push_back(std::move(current));
  }
  return m;
}

struct Totals {
  double person_seconds = 0.0, observed_seconds = 0.0;
};

// One robot seeing the union: every kStep the people within the footprint of either robot, and
// every second (the robots move 5 cm in it) the cells, counted once.
Totals UnionTruth(double t0, const std::vector<Walker>& crowd) {
  const geometry::GridGeometry g(0.2);
  Totals truth;
  const int steps = static_cast<int>(std::lround(kDuration / kStep));
  for (int k = 0; k < steps; ++k) {
    const double t = t0 + k * kStep;
    const maps::TrackPoint a = RobotAt(t0, t, -4, -15), b = RobotAt(t0, t, 4, 15);
    if (k % 5 == 0) {
      int cells = 0;
      for (int i = -130; i < 130; ++i) {
        for (int j = -75; j < 75; ++j) {
          const geometry::Position c = g.CellCentre({i, j});
          const maps::TrackPoint p{t + 2 * kStep, c.x, c.y};  // the middle of the second
          cells += Sees(RobotAt(t0, p.t, -4, -15), p) || Sees(RobotAt(t0, p.t, 4, 15), p);
        }
      }
      truth.observed_seconds += cells * 5 * kStep;
    }
    for (const Walker& w : crowd) {
      const maps::TrackPoint& p = w.path[static_cast<size_t>(k)];
      if (Sees(a, p) || Sees(b, p)) truth.person_seconds += kStep;
    }
  }
  return truth;
}

Totals Stored(MapStore& store, int slot) {
  return {store.ReadSlotLayer("hall", maps::StoredLayer::kPersonSeconds, slot).SumKnown(),
          store.ReadSlotLayer("hall", maps::StoredLayer::kObservedSeconds, slot).SumKnown()};
}

// Two robots cross a hall of 30 people in opposite lanes 8 m apart, their 10 m footprints
// overlapping most of the way: the site's layers hold what one robot seeing the union of their
// footprints would have, within 5 % (the trackers' noise moves people across cell borders, the
// fused tracks average it). Stored a week apart, the same recordings add up.
TEST(ConcurrentMissionsTest, TwoRobotsCrossingOneCrowdCountPeopleAndCellsOnce) {
  testing::TempDir dir{"concurrent_missions"};
  testing::TestDatabase db(dir);
  MapStoreConfig config;
  config.path = db.path();
  config.synchronous_full = false;
  MapStore store(config);
  store.CreateSite({"hall", "hall", "UTC", 0.2, 60});
  const double t0 = ParseRfc3339("2026-12-07T10:05:00Z").value();  // mon-10
  std::mt19937 rng(21);
  const std::vector<Walker> crowd = Crowd(30, t0, rng);
  const maps::MissionData a = Robot("a", t0, -4, -15, crowd, rng);
  const maps::MissionData b = Robot("b", t0, 4, 15, crowd, rng);
  store.ImportMission(a);
  const Totals alone = Stored(store, 10);
  store.ImportMission(b);
  const Totals together = Stored(store, 10), truth = UnionTruth(t0, crowd);
  EXPECT_NEAR(together.observed_seconds, truth.observed_seconds, 0.05 * truth.observed_seconds);
  EXPECT_NEAR(together.person_seconds, truth.person_seconds, 0.05 * truth.person_seconds);
  // The same recording of b a week later is a look of its own: what b sees alone, so a's and
  // b's looks apart add up to more than they saw together.
  maps::MissionData b_later = b;
  b_later.mission.id = "b-later";
  for (auto& p : b_later.poses) p.t += 7 * 86400.0;
  for (auto& track : b_later.tracks) {
    for (auto& p : track.points) p.t += 7 * 86400.0;
  }
  b_later.mission.start_t = *b.mission.start_t + 7 * 86400.0;
  b_later.mission.end_t = *b.mission.end_t + 7 * 86400.0;
  store.ImportMission(b_later);
  const Totals both_weeks = Stored(store, 10);
  const Totals b_alone{both_weeks.person_seconds - together.person_seconds,
                       both_weeks.observed_seconds - together.observed_seconds};
  std::printf(
      "person-seconds: together %.0f, one robot seeing the union %.0f, a and b apart %.0f\n"
      "observed cell-seconds: together %.0f, union %.0f, apart %.0f\n",
      together.person_seconds, truth.person_seconds, alone.person_seconds + b_alone.person_seconds,
      together.observed_seconds, truth.observed_seconds,
      alone.observed_seconds + b_alone.observed_seconds);
  EXPECT_GT(alone.observed_seconds + b_alone.observed_seconds, 1.05 * truth.observed_seconds);
  EXPECT_GT(alone.person_seconds + b_alone.person_seconds, 1.05 * truth.person_seconds);
  // Moved to that week, b no longer shares a's time: a is alone again, and b with its copy
  // is one look.
  maps::MissionData b_moved = b_later;
  b_moved.mission.id = "b";
  store.ImportMission(b_moved);
  const Totals moved = Stored(store, 10);
  EXPECT_NEAR(store.ReadMissionLayer("a", maps::StoredLayer::kObservedSeconds).SumKnown(),
              alone.observed_seconds, 1e-6 * alone.observed_seconds);
  EXPECT_NEAR(moved.observed_seconds, alone.observed_seconds + b_alone.observed_seconds,
              1e-3 * moved.observed_seconds);
  EXPECT_NEAR(moved.person_seconds, alone.person_seconds + b_alone.person_seconds,
              1e-2 * moved.person_seconds);
}

// A robot standing at (x, 0) over [t0 + from, t0 + to), seeing nobody.
maps::MissionData Standing(const std::string& id, double t0, double x, double from, double to) {
  maps::MissionData m;
  m.mission = {id, "hall", id, t0 + from, t0 + to, true};
  for (double t = from; t <= to + 1e-9; t += 0.5) m.poses.push_back({t0 + t, x, 0.0, 0.0});
  return m;
}

// Seconds some robot of `robots` (x, from, to) had the cell centre c within its footprint: the
// union of their intervals, exactly.
double UnionSeconds(geometry::Position c, const std::vector<std::array<double, 3>>& robots) {
  std::vector<std::pair<double, double>> spans;
  for (const auto& [x, from, to] : robots) {
    if (std::hypot(c.x - x, c.y) <= kRadius) spans.push_back({from, to});
  }
  std::sort(spans.begin(), spans.end());
  double total = 0.0, end = -1e300;
  for (const auto& [a, b] : spans) {
    const double from = std::max(a, end);
    if (b > from) total += b - from;
    end = std::max(end, b);
  }
  return total;
}

double UnionTruth(const std::vector<std::array<double, 3>>& robots) {
  const geometry::GridGeometry g(0.2);
  double total = 0.0;
  for (int i = -60; i < 160; ++i) {
    for (int j = -60; j < 60; ++j) total += UnionSeconds(g.CellCentre({i, j}), robots);
  }
  return total;
}

// Robots on staggered shifts make a chain (a with b, b with c, never a with c), stored in any
// order and one of them moved later: at every moment the site holds what the robots there saw
// together, once.
TEST(ConcurrentMissionsTest, AChainOfOverlappingShiftsCountsEachMomentOnce) {
  testing::TempDir dir{"concurrent_chain"};
  testing::TestDatabase db(dir);
  MapStoreConfig config;
  config.path = db.path();
  config.synchronous_full = false;
  MapStore store(config);
  store.CreateSite({"hall", "hall", "UTC", 0.2, 60});
  const double t0 = ParseRfc3339("2026-12-07T10:00:00Z").value();
  std::vector<std::array<double, 3>> robots = {
      {0, 0, 1000}, {5, 500, 1500}, {10, 1200, 2200}, {15, 1800, 2800}};
  const char* ids[] = {"a", "b", "c", "d"};
  for (const int k : {2, 0, 3, 1}) {
    store.ImportMission(Standing(ids[k], t0, robots[k][0], robots[k][1], robots[k][2]));
  }
  auto stored = [&] {
    double total = 0.0;
    for (const int slot : {10, 11}) {
      total += store.ReadSlotLayer("hall", maps::StoredLayer::kObservedSeconds, slot).SumKnown();
    }
    return total;
  };
  EXPECT_NEAR(stored(), UnionTruth(robots), 1e-6 * UnionTruth(robots));
  // b moves to start with a: a's, c's and d's shares follow.
  robots[1] = {5, 0, 1000};
  store.ImportMission(Standing("b", t0, robots[1][0], robots[1][1], robots[1][2]));
  EXPECT_NEAR(stored(), UnionTruth(robots), 1e-6 * UnionTruth(robots));
}

}  // namespace
}  // namespace cleanmap::mapstore

#include "maps/human_layers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/time_format.h"
#include "maps/static_map.h"

namespace cleanmap::maps {
namespace {

int CountNonZero(const TiledLayer& layer) {
  int n = 0;
  for (const auto& [t, tile] : layer.tiles()) {
    for (double v : tile) n += v != 0.0;
  }
  return n;
}

double Sum(const TiledLayer& layer) {
  double sum = 0.0;
  for (const auto& [t, tile] : layer.tiles()) {
    for (double v : tile) sum += v;
  }
  return sum;
}

class HumanLayersTest : public ::testing::Test {
 protected:
  HumanLayerAccumulator MakeAccumulator(HumanLayerConfig config = {}) {
    return HumanLayerAccumulator(geometry::GridGeometry(0.2), SlotScheme("UTC", 60), config);
  }
  // Monday 2026-12-07 10:00:00Z, well inside slot mon-10.
  const double t0_ = ParseRfc3339("2026-12-07T10:00:00Z").value();
  const int mon10_ = 10;
};

TEST_F(HumanLayersTest, SegmentTimeIsSharedByLengthInsideEachCell) {
  auto acc = MakeAccumulator();
  acc.AddTrack({{t0_, 0.1, 0.1}, {t0_ + 10, 1.1, 0.1}});
  const HumanSlotLayers& l = acc.layers().at(mon10_);
  EXPECT_NEAR(l.person_seconds.Get({0, 0}), 1.0, 1e-9);
  for (int i = 1; i <= 4; ++i) EXPECT_NEAR(l.person_seconds.Get({i, 0}), 2.0, 1e-9) << i;
  EXPECT_NEAR(l.person_seconds.Get({5, 0}), 1.0, 1e-9);
  EXPECT_EQ(CountNonZero(l.passes), 6);
  EXPECT_DOUBLE_EQ(l.passes.SumKnown(), 6.0);
}

// A lidar tracks people beyond the footprint that counts as observed; those seconds would land in
// cells nobody was observing and push their presence above one.
TEST_F(HumanLayersTest, OnlyTrackTimeInsideTheRobotsFootprintCounts) {
  HumanLayerConfig config;
  config.footprint_radius_m = 5.0;
  auto acc = MakeAccumulator(config);
  std::vector<Pose> robot;  // standing at the origin for 20 s
  for (int k = 0; k <= 20; ++k) robot.push_back({t0_ + k, 0.0, 0.0, 0.0});
  std::vector<TrackPoint> walk;  // from 8 m away straight through the robot's position, 1 m/s
  for (int k = 0; k <= 16; ++k) walk.push_back({t0_ + 2 + k, 8.0 - k, 0.0});
  acc.AddTrack(walk, robot);
  acc.AddFootprintPath(robot);
  const HumanSlotLayers& l = acc.layers().at(mon10_);
  // Samples inside from x = 5 (t0 + 5) to x = -5 (t0 + 15): 10 s; before and after, nothing
  // (clipped at samples: a tracker's 10 Hz points lose a tenth of a second at the edge).
  EXPECT_NEAR(l.person_seconds.SumKnown(), 10.0, 1e-9);
  EXPECT_EQ(l.person_seconds.Get(geometry::GridGeometry(0.2).CellOf({7.5, 0.0})), 0.0);
  // And after the last pose nothing is observed: a track there adds nothing.
  auto later = MakeAccumulator(config);
  later.AddTrack({{t0_ + 30, 1.0, 0.0}, {t0_ + 31, 1.5, 0.0}}, robot);
  EXPECT_TRUE(later.layers().empty() || later.layers().at(mon10_).person_seconds.SumKnown() == 0);
  // Without poses (a mission of tracks alone) everything counts, as before.
  auto unclipped = MakeAccumulator(config);
  unclipped.AddTrack(walk);
  EXPECT_NEAR(unclipped.layers().at(mon10_).person_seconds.SumKnown(), 16.0, 1e-9);
}

TEST_F(HumanLayersTest, FastWalkerLeavesNoGaps) {
  HumanLayerConfig config;
  config.max_track_speed_mps = 50.0;  // 17.5 m/s below: a test of rasterisation, not of speed
  auto acc = MakeAccumulator(config);
  // 7 m diagonal in one 0.4 s step: every crossed cell must be entered.
  acc.AddTrack({{t0_, -3.05, -2.03}, {t0_ + 0.4, 3.97, 1.51}});
  const HumanSlotLayers& l = acc.layers().at(mon10_);
  const geometry::GridGeometry g(0.2);
  const geometry::CellIndex a = g.CellOf({-3.05, -2.03}), b = g.CellOf({3.97, 1.51});
  // A 4-connected path from a to b visits |di| + |dj| + 1 cells.
  EXPECT_EQ(CountNonZero(l.passes), std::abs(b.i - a.i) + std::abs(b.j - a.j) + 1);
  EXPECT_NEAR(l.person_seconds.SumKnown(), (t0_ + 0.4) - t0_, 1e-12);
  // Every sampled point of the segment lies in a cell with a pass.
  for (int k = 0; k <= 1000; ++k) {
    const double f = k / 1000.0;
    const geometry::CellIndex c = g.CellOf({-3.05 + 7.02 * f, -2.03 + 3.54 * f});
    EXPECT_EQ(l.passes.Get(c), 1.0) << "sample " << k;
  }
}

TEST_F(HumanLayersTest, PassesCountDistinctTrajectoriesNotVisits) {
  auto acc = MakeAccumulator();
  // One person walks back and forth through cell (0,0) three times.
  acc.AddTrack({{t0_, 0.1, 0.1}, {t0_ + 1, 0.5, 0.1}, {t0_ + 2, 0.1, 0.1}, {t0_ + 3, 0.5, 0.1}});
  acc.AddTrack({{t0_, 0.1, 0.3}, {t0_ + 1, 0.1, 0.1}});  // a second person enters it once
  const HumanSlotLayers& l = acc.layers().at(mon10_);
  EXPECT_DOUBLE_EQ(l.passes.Get({0, 0}), 2.0);
  EXPECT_DOUBLE_EQ(l.passes.Get({2, 0}), 1.0);
  EXPECT_DOUBLE_EQ(l.passes.Get({0, 1}), 1.0);
}

TEST_F(HumanLayersTest, SegmentsCrossingASlotBoundaryAreSplit) {
  HumanLayerConfig config;
  config.max_track_gap_s = 60.0;  // one 40 s segment
  auto acc = MakeAccumulator(config);
  const double boundary = ParseRfc3339("2026-12-07T11:00:00Z").value();
  acc.AddTrack({{boundary - 10, 0.1, 0.1}, {boundary + 30, 4.1, 0.1}});
  ASSERT_EQ(acc.layers().size(), 2u);
  const HumanSlotLayers& before = acc.layers().at(10);
  const HumanSlotLayers& after = acc.layers().at(11);
  EXPECT_NEAR(before.person_seconds.SumKnown(), 10.0, 1e-9);
  EXPECT_NEAR(after.person_seconds.SumKnown(), 30.0, 1e-9);
  // The split point (x = 1.1) is in cell 5: that cell is entered in both slots.
  EXPECT_DOUBLE_EQ(before.passes.Get({5, 0}), 1.0);
  EXPECT_DOUBLE_EQ(after.passes.Get({5, 0}), 1.0);
  EXPECT_DOUBLE_EQ(before.passes.Get({6, 0}), 0.0);
  EXPECT_DOUBLE_EQ(after.passes.Get({4, 0}), 0.0);
}

TEST_F(HumanLayersTest, PersonSecondsConserveTrackDurations) {
  auto acc = MakeAccumulator();
  std::mt19937 rng(7);
  std::normal_distribution<double> step(0.0, 0.6);
  double expected = 0;
  for (int person = 0; person < 200; ++person) {
    std::vector<TrackPoint> points;
    double t = t0_ + person * 37.0, x = step(rng) * 10, y = step(rng) * 10;
    for (int k = 0; k < 300; ++k) {
      points.push_back({t, x, y});
      t += 0.4;
      x += step(rng);
      y += step(rng);
    }
    expected += points.back().t - points.front().t;
    acc.AddTrack(points);
  }
  double total = 0;
  for (const auto& [slot, l] : acc.layers()) total += l.person_seconds.SumKnown();
  EXPECT_NEAR(total, expected, 1e-6 * expected);
  EXPECT_NEAR(acc.rasterised_track_seconds(), expected, 1e-9 * expected);
}

TEST_F(HumanLayersTest, ImplausiblySpeedySegmentsAreNotInterpolated) {
  auto acc = MakeAccumulator();  // 15 m/s at most by default
  acc.AddTrack({{t0_, 0.1, 0.1}, {t0_ + 1, 1000.1, 0.1}});
  const HumanSlotLayers& l = acc.layers().at(mon10_);
  EXPECT_EQ(l.person_seconds.SumKnown(), 0.0);
  EXPECT_EQ(l.passes.SumKnown(), 2.0);  // both samples' cells, nothing between
}

TEST_F(HumanLayersTest, LongGapsAreNotInterpolated) {
  HumanLayerConfig config;
  config.max_track_gap_s = 5.0;
  auto acc = MakeAccumulator(config);
  acc.AddTrack({{t0_, 0.1, 0.1}, {t0_ + 1, 0.3, 0.1}, {t0_ + 60, 3.1, 0.1}});
  const HumanSlotLayers& l = acc.layers().at(mon10_);
  EXPECT_NEAR(l.person_seconds.SumKnown(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(l.passes.Get({15, 0}), 1.0);  // the far sample's cell was entered
  EXPECT_DOUBLE_EQ(l.passes.Get({8, 0}), 0.0);   // but nothing in between
}

TEST_F(HumanLayersTest, FootprintCoversCellsWhoseCentreIsWithinTheRadius) {
  HumanLayerConfig config;
  config.footprint_radius_m = 1.0;
  auto acc = MakeAccumulator(config);
  const geometry::Position centre{0.37, -0.52};
  acc.AddFootprintPath({{t0_, centre.x, centre.y, 0}, {t0_ + 2.5, centre.x, centre.y, 0}});
  const TiledLayer& observed = acc.layers().at(mon10_).observed_seconds;
  const geometry::GridGeometry g(0.2);
  int inside = 0;
  for (int i = -20; i <= 20; ++i) {
    for (int j = -20; j <= 20; ++j) {
      const geometry::Position c = g.CellCentre({i, j});
      const bool in = std::hypot(c.x - centre.x, c.y - centre.y) <= 1.0;
      inside += in;
      EXPECT_DOUBLE_EQ(observed.Get({i, j}), in ? 2.5 : 0.0) << i << "," << j;
    }
  }
  EXPECT_EQ(CountNonZero(observed), inside);
}

// Two robots whose footprints overlap: a cell both see at the same moment is observed once, one
// they see at different moments for each; a person in both footprints counts once.
TEST_F(HumanLayersTest, SeveralRobotsObserveTheUnionOfTheirFootprints) {
  HumanLayerConfig config;
  config.footprint_radius_m = 1.0;
  auto acc = MakeAccumulator(config);
  // a stands at x = 0 over [0, 10) s; b at x = 1 over [5, 15) s.
  const std::vector<Pose> a = {{t0_, 0.1, 0.1, 0}, {t0_ + 10, 0.1, 0.1, 0}};
  const std::vector<Pose> b = {{t0_ + 5, 1.1, 0.1, 0}, {t0_ + 15, 1.1, 0.1, 0}};
  acc.AddTrack({{t0_ + 6, 0.55, 0.1}, {t0_ + 8, 0.55, 0.1}}, {std::span<const Pose>(a), b});
  acc.AddFootprintPaths({a, b});
  const HumanSlotLayers& layers = acc.layers().at(mon10_);
  const geometry::GridGeometry g(0.2);
  EXPECT_DOUBLE_EQ(layers.observed_seconds.Get(g.CellOf({0.5, 0.1})), 15.0);   // both: union
  EXPECT_DOUBLE_EQ(layers.observed_seconds.Get(g.CellOf({-0.5, 0.1})), 10.0);  // a only
  EXPECT_DOUBLE_EQ(layers.observed_seconds.Get(g.CellOf({1.7, 0.1})), 10.0);   // b only
  EXPECT_NEAR(Sum(layers.person_seconds), 2.0, 1e-9);
}

TEST_F(HumanLayersTest, WithAStaticMapOnlyVisibleCellsAreObserved) {
  HumanLayerConfig config;
  config.footprint_radius_m = 3.0;
  auto acc = MakeAccumulator(config);
  // A wall two cells thick at x in [1.0, 1.4), y in [-1, 1); free floor elsewhere.
  StaticMap map;
  map.i0 = -20;
  map.j0 = -20;
  map.width = map.height = 40;
  map.cells.assign(1600, 0);
  for (int32_t j = -5; j < 5; ++j) {
    for (int32_t i = 5; i < 7; ++i) map.cells[static_cast<size_t>((j + 20) * 40 + i + 20)] = 100;
  }
  ASSERT_TRUE(acc.UseStaticMap(map));
  acc.AddFootprintPath({{t0_, 0.1, 0.1, 0}, {t0_ + 4, 0.1, 0.1, 0}});
  const TiledLayer& observed = acc.layers().at(mon10_).observed_seconds;
  const geometry::GridGeometry g(0.2);
  EXPECT_DOUBLE_EQ(observed.Get(g.CellOf({0.9, 0.1})), 4.0);   // before the wall
  EXPECT_DOUBLE_EQ(observed.Get(g.CellOf({1.1, 0.1})), 4.0);   // its face
  EXPECT_DOUBLE_EQ(observed.Get(g.CellOf({1.3, 0.1})), 0.0);   // its inside
  EXPECT_DOUBLE_EQ(observed.Get(g.CellOf({2.5, 0.1})), 0.0);   // behind it
  EXPECT_DOUBLE_EQ(observed.Get(g.CellOf({-2.5, 0.1})), 4.0);  // the other way
  EXPECT_DOUBLE_EQ(observed.Get(g.CellOf({1.9, 2.3})), 4.0);   // past its end

  // A map of another cell size is not used.
  StaticMap coarse = map;
  coarse.cell_size = 0.5;
  auto other = MakeAccumulator(config);
  EXPECT_FALSE(other.UseStaticMap(coarse));
}

TEST_F(HumanLayersTest, FootprintIntegratesAMovingRobotAndSkipsPoseGaps) {
  HumanLayerConfig config;
  config.footprint_radius_m = 10.0;
  config.max_pose_gap_s = 5.0;
  auto acc = MakeAccumulator(config);
  std::vector<Pose> poses;
  for (int k = 0; k <= 600; ++k) poses.push_back({t0_ + 0.1 * k, 0.05 * k, 0.0, 0.0});
  poses.push_back({t0_ + 600, 0, 0, 0});  // 540 s gap: not observation
  acc.AddFootprintPath(poses);
  const TiledLayer& observed = acc.layers().at(mon10_).observed_seconds;
  // The robot drives 30 m at 0.5 m/s: the cell centred at x = 15.1 is within 10 m of it while
  // it is between x = 5.1 and 25.1, i.e. for 40 s (anchoring moves positions by < half a cell).
  EXPECT_NEAR(observed.Get(geometry::GridGeometry(0.2).CellOf({15.0, 0.0})), 40.0, 0.5);
  // Far beyond the path plus radius: never observed.
  EXPECT_DOUBLE_EQ(observed.Get(geometry::GridGeometry(0.2).CellOf({45.0, 0.0})), 0.0);
  double max_cell = 0;
  for (const auto& [t, tile] : observed.tiles()) {
    for (double v : tile) max_cell = std::max(max_cell, v);
  }
  EXPECT_LE(max_cell, 60.0 + 1e-9);
}

TEST_F(HumanLayersTest, ObservedBoxSpansSlots) {
  auto acc = MakeAccumulator();
  acc.AddObservedBox({-2, -1}, {3, 4}, t0_ + 1800, t0_ + 5400);
  EXPECT_DOUBLE_EQ(acc.layers().at(10).observed_seconds.Get({-2, -1}), 1800);
  EXPECT_DOUBLE_EQ(acc.layers().at(11).observed_seconds.Get({3, 4}), 1800);
  EXPECT_EQ(CountNonZero(acc.layers().at(11).observed_seconds), 6 * 6);
}

}  // namespace
}  // namespace cleanmap::maps

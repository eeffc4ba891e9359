#include "sim/crowd_space.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cleanmap::sim {
namespace {

// Someone walking along y = 0 at 1 m/s from x = 0 at t = 100, sampled every 0.5 s for 20 s.
PersonTrack Walking(double radius) {
  PersonTrack p;
  p.radius = radius;
  for (double s = 0; s <= 20; s += 0.5) p.points.push_back({100 + s, s, 0});
  return p;
}

TEST(CrowdSpaceTest, InterpolatesPositionsBetweenSamples) {
  const PersonTrack p = Walking(0.2);
  Eigen::Vector2d at;
  ASSERT_TRUE(PositionAt(p.points, 105.25, &at));
  EXPECT_NEAR(at.x(), 5.25, 1e-9);
  EXPECT_FALSE(PositionAt(p.points, 99.9, &at));
  EXPECT_FALSE(PositionAt(p.points, 120.1, &at));
}

TEST(CrowdSpaceTest, MeasuresTheGapBetweenBodiesWhereAndWhenTheyAre) {
  const PersonTrack walker = Walking(0.2);
  CrowdSpace space;
  space.Add(walker);
  // At t = 110 the walker is at x = 10: a body of 0.25 at (10, 0.6) leaves 0.15 m.
  EXPECT_NEAR(space.Clearance(110.0, {10.0, 0.6}, 0.25), 0.15, 1e-9);
  EXPECT_LT(space.Clearance(110.0, {10.1, 0.0}, 0.25), 0.0);  // overlapping
  // Across a cell boundary (at x = 12 for the default reach), and between samples.
  EXPECT_NEAR(space.Clearance(111.75, {12.1, 0.8}, 0.2), std::hypot(0.35, 0.8) - 0.4, 1e-9);
  // Nobody near, or nobody then.
  EXPECT_TRUE(std::isinf(space.Clearance(110.0, {2.0, 0.0}, 0.25)));
  EXPECT_TRUE(std::isinf(space.Clearance(130.0, {20.0, 0.0}, 0.25)));
  space.ForgetBefore(115.0);
  EXPECT_TRUE(std::isinf(space.Clearance(110.0, {10.0, 0.6}, 0.25)));
  EXPECT_NEAR(space.Clearance(116.0, {16.0, 0.6}, 0.25), 0.15, 1e-9);
}

TEST(CrowdSpaceTest, FindsWhoPassesAStandingSpotDuringAStay) {
  const PersonTrack walker = Walking(0.2);
  CrowdSpace space;
  space.Add(walker);
  // Standing at (12, 0.5) over [100, 130]: the walker passes at t = 112, 0.05 m from the body.
  EXPECT_NEAR(space.ClearanceOver(100, 130, {12.0, 0.5}, 0.25), 0.05, 1e-9);
  EXPECT_TRUE(std::isinf(space.ClearanceOver(100, 105, {12.0, 0.5}, 0.25)));  // not yet there
  EXPECT_NEAR(space.ClearanceOver(111, 113, {12.0, 0.9}, 0.25), 0.45, 1e-9);
}

}  // namespace
}  // namespace cleanmap::sim

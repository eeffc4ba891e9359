#include "geometry/pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace cleanmap::geometry {
namespace {

TEST(PoseTest, InterpolationTakesTheShortWayRound) {
  const Pose2D a{0, 0, M_PI - 0.1}, b{2, 4, -M_PI + 0.1};
  const Pose2D mid = InterpolatePose(a, 10.0, b, 12.0, 11.0);
  EXPECT_NEAR(mid.x, 1.0, 1e-12);
  EXPECT_NEAR(mid.y, 2.0, 1e-12);
  EXPECT_NEAR(std::abs(mid.yaw), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-M_PI), M_PI, 1e-12);
}

TEST(PoseTest, TrajectoryIsInterpolatedInsideAndHeldOutside) {
  const std::vector<StampedPose> trajectory = {
      {100.0, 0.0, 0.0, 0.0}, {101.0, 1.0, 0.0, M_PI / 2}, {103.0, 1.0, 4.0, M_PI / 2}};
  const Pose2D before = PoseAt(trajectory, 50.0);
  EXPECT_EQ(before.x, 0.0);
  EXPECT_EQ(before.yaw, 0.0);
  const Pose2D between = PoseAt(trajectory, 102.5);
  EXPECT_NEAR(between.x, 1.0, 1e-12);
  EXPECT_NEAR(between.y, 3.0, 1e-12);
  EXPECT_NEAR(between.yaw, M_PI / 2, 1e-12);
  const Pose2D at_sample = PoseAt(trajectory, 101.0);
  EXPECT_NEAR(at_sample.x, 1.0, 1e-12);
  EXPECT_NEAR(at_sample.y, 0.0, 1e-12);
  const Pose2D after = PoseAt(trajectory, 1e6);
  EXPECT_EQ(after.y, 4.0);
}

TEST(PoseTest, StampedPoseRoundTripsThePlanarPose) {
  const Pose2D pose{3.0, -2.0, 0.25};
  const StampedPose stamped = StampedPose::At(42.0, pose);
  EXPECT_EQ(stamped.t, 42.0);
  EXPECT_EQ(stamped.pose().x, 3.0);
  EXPECT_EQ(stamped.pose().y, -2.0);
  EXPECT_EQ(stamped.pose().yaw, 0.25);
  EXPECT_EQ(stamped.pose().position(), (Position{3.0, -2.0}));
}

}  // namespace
}  // namespace cleanmap::geometry

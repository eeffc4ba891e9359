#include "perception/rgbd/ground_plane.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

namespace cleanmap::perception {
namespace {

constexpr double kCameraHeight = 0.55;

// A floor 0.55 m below a level camera (optical y down), with 1 cm noise, and a wall 3 m ahead
// that holds more points than the floor does: the tilt limit is what picks the floor.
std::vector<Eigen::Vector3f> FloorAndWall(double floor_share, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> x(-2, 2), z(0.5, 3), y(-1.5, 0.5);
  std::normal_distribution<float> noise(0, 0.01f);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 3000; ++i) {
    if (i < floor_share * 3000) {
      points.emplace_back(x(rng), static_cast<float>(kCameraHeight) + noise(rng), z(rng));
    } else {
      points.emplace_back(x(rng), y(rng), 3.0f + noise(rng));
    }
  }
  return points;
}

TEST(GroundPlaneTest, FindsTheFloorUnderAWallThatHasMorePoints) {
  const auto points = FloorAndWall(0.3, 4);
  const auto floor = FitGroundPlane(points, GroundPlaneConfig{});
  ASSERT_TRUE(floor);
  EXPECT_GT(floor->normal.dot(Eigen::Vector3d(0, -1, 0)), std::cos(0.5 * M_PI / 180.0));
  EXPECT_NEAR(floor->offset, kCameraHeight, 0.005);
  EXPECT_NEAR(floor->Height({0, 0, 2}), kCameraHeight, 0.005);  // the camera's axis
  EXPECT_NEAR(floor->Height({0, kCameraHeight, 2}), 0, 0.005);
}

TEST(GroundPlaneTest, NoFloorWhenTooFewPointsLieOnOne) {
  GroundPlaneConfig config;
  config.min_share = 0.2;
  EXPECT_FALSE(FitGroundPlane(FloorAndWall(0.1, 5), config));
  EXPECT_TRUE(FitGroundPlane(FloorAndWall(0.3, 5), config));
}

TEST(GroundPlaneTest, AWallOnlyIsNoFloor) {
  EXPECT_FALSE(FitGroundPlane(FloorAndWall(0.0, 6), GroundPlaneConfig{}));
  EXPECT_FALSE(FitGroundPlane(std::vector<Eigen::Vector3f>(2), GroundPlaneConfig{}));
}

TEST(GroundPlaneTest, FollowsATiltedCamera) {
  // The camera pitched down by 10 degrees: in its frame, the floor's normal turns with it.
  const double pitch = 10 * M_PI / 180;
  const Eigen::Matrix3f turn =
      Eigen::AngleAxisf(static_cast<float>(pitch), Eigen::Vector3f::UnitX()).toRotationMatrix();
  std::vector<Eigen::Vector3f> points;
  for (const Eigen::Vector3f& p : FloorAndWall(0.5, 7)) points.push_back(turn * p);
  const auto floor = FitGroundPlane(points, GroundPlaneConfig{});
  ASSERT_TRUE(floor);
  const Eigen::Vector3d expected = (turn.cast<double>() * Eigen::Vector3d(0, -1, 0));
  EXPECT_GT(floor->normal.dot(expected), std::cos(0.5 * M_PI / 180.0));
  EXPECT_NEAR(floor->offset, kCameraHeight, 0.005);
}

TEST(GroundPlaneTest, OnlyPointsWellBelowTheCameraMayBeFloor) {
  const GroundPlaneConfig config;  // 0.2 m
  EXPECT_TRUE(MayBeFloor({0, 0.3f, 2}, config));
  EXPECT_FALSE(MayBeFloor({0, 0.1f, 2}, config));
  EXPECT_FALSE(MayBeFloor({0, -1, 2}, config));
}

}  // namespace
}  // namespace cleanmap::perception

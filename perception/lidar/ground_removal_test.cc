#include "perception/lidar/ground_removal.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "tests/testing/vlp16_scene.h"

namespace cleanmap::perception {
namespace {

// The scene as a lidar pitched down by `pitch` would see it: the cloud turned into its frame.
LidarCloud Pitched(LidarCloud cloud, double pitch) {
  const Eigen::Matrix3f sensor_from_level =
      Eigen::AngleAxisf(static_cast<float>(-pitch), Eigen::Vector3f::UnitY()).toRotationMatrix();
  for (LidarPoint& p : cloud) {
    const Eigen::Vector3f q = sensor_from_level * Eigen::Vector3f(p.x, p.y, p.z);
    p.x = q.x(), p.y = q.y(), p.z = q.z();
  }
  return cloud;
}

// Points that truly are floor: in the level frame, within 3 cm of z = -height.
int FloorPointsKept(const LidarCloud& level, const ClusterIndices& kept, float height) {
  int floor = 0;
  for (int k : kept) floor += std::abs(level[static_cast<size_t>(k)].z + height) < 0.03f ? 1 : 0;
  return floor;
}

TEST(GroundRemovalTest, FitsTheFloorUnderATiltedMount) {
  testing::SceneConfig scene = testing::SupermarketScene();
  scene.range_noise = 0.03f;  // the VLP-16's datasheet accuracy
  const LidarCloud level = testing::RenderVlp16(scene);
  const double pitch = 4.0 * M_PI / 180.0;
  const LidarCloud cloud = Pitched(level, pitch);
  const GroundConfig fitted;
  const FloorPlane floor = EstimateFloor(cloud, scene.sensor_height, fitted);
  ASSERT_TRUE(floor.fitted);
  EXPECT_NEAR(std::acos(floor.normal.z()), pitch, 0.3 * M_PI / 180.0);
  EXPECT_NEAR(floor.offset, scene.sensor_height, 0.02f);
  // The fitted plane takes the whole floor away; the mount's level plane leaves the far floor,
  // which the tilt lifts above the margin, to be clustered into floor-sized blobs.
  const ClusterIndices kept = PointsAboveGround(cloud, scene.sensor_height, -0.8f, 2.0f, fitted);
  EXPECT_LT(FloorPointsKept(level, kept, scene.sensor_height), 20);
  GroundConfig level_mount;
  level_mount.model = GroundModel::kSensorHeight;
  const ClusterIndices naive =
      PointsAboveGround(cloud, scene.sensor_height, -0.8f, 2.0f, level_mount);
  EXPECT_GT(FloorPointsKept(level, naive, scene.sensor_height), 1000);
}

TEST(GroundRemovalTest, ThePassThroughOnTheFloorKeepsHalfOfIt) {
  testing::SceneConfig scene = testing::SupermarketScene();
  scene.range_noise = 0.03f;
  const LidarCloud cloud = testing::RenderVlp16(scene);
  GroundConfig reference;
  reference.model = GroundModel::kPassThrough;
  const int kept_by_reference = FloorPointsKept(
      cloud, PointsAboveGround(cloud, scene.sensor_height, -0.8f, 2.0f, reference), 0.8f);
  const int kept_by_fit = FloorPointsKept(
      cloud, PointsAboveGround(cloud, scene.sensor_height, -0.8f, 2.0f, GroundConfig{}), 0.8f);
  EXPECT_GT(kept_by_reference, 3000);  // z_min = -0.8 m is the floor itself at a 0.8 m mount
  EXPECT_EQ(kept_by_fit, 0);
}

TEST(GroundRemovalTest, WithoutFloorReturnsTheMountsPlaneIsUsed) {
  LidarCloud wall;  // a wall 3 m ahead, nothing below 0.5 m under the sensor
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j)
      wall.push_back({3.0f, -1.0f + 0.05f * float(i), -0.5f + 0.05f * float(j), 9});
  }
  const FloorPlane floor = EstimateFloor(wall, 0.8f, GroundConfig{});
  EXPECT_FALSE(floor.fitted);
  EXPECT_FLOAT_EQ(floor.offset, 0.8f);
  EXPECT_EQ(PointsAboveGround(wall, 0.8f, -0.8f, 2.0f, GroundConfig{}).size(), wall.size());
}

TEST(GroundRemovalTest, NonFinitePointsAreNeverKept) {
  LidarCloud cloud = {{0, 0, NAN, 1}, {1, 1, INFINITY, 1}, {1, 1, 0, 1}};
  for (const GroundModel model :
       {GroundModel::kPassThrough, GroundModel::kSensorHeight, GroundModel::kFittedPlane}) {
    GroundConfig config;
    config.model = model;
    EXPECT_EQ(PointsAboveGround(cloud, 0.8f, -0.8f, 2.0f, config), ClusterIndices{2});
  }
}

}  // namespace
}  // namespace cleanmap::perception

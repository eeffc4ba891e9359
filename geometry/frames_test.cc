#include "geometry/frames.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cleanmap::geometry {
namespace {

TEST(FramesTest, SensorPointReachesTheMapThroughExtrinsicsAndPose) {
  // Lidar 0.5 m ahead of the rotation centre, 1.2 m up; robot at (10, 5) facing +y.
  Extrinsics lidar;
  lidar.translation = {0.5, 0.0, 1.2};
  const Pose2D pose{10.0, 5.0, M_PI / 2};
  // A point 2 m straight ahead of the lidar, at floor height relative to the sensor -1.2 m.
  const Eigen::Vector3d p = MapFromSensor(pose, lidar) * Eigen::Vector3d(2.0, 0.0, -1.2);
  EXPECT_NEAR(p.x(), 10.0, 1e-12);
  EXPECT_NEAR(p.y(), 5.0 + 2.5, 1e-12);
  EXPECT_NEAR(p.z(), 0.0, 1e-12);
}

TEST(FramesTest, PitchedCameraLooksDownAtTheFloor) {
  // A floor camera pitched 90 deg down (x forward becomes -z).
  Extrinsics camera;
  camera.translation = {0.3, 0.0, 0.4};
  camera.pitch = M_PI / 2;
  const Eigen::Vector3d p = RobotFromSensor(camera) * Eigen::Vector3d(0.4, 0.0, 0.0);
  EXPECT_NEAR(p.x(), 0.3, 1e-12);
  EXPECT_NEAR(p.z(), 0.0, 1e-12);
}

}  // namespace
}  // namespace cleanmap::geometry

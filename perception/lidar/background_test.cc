#include "perception/lidar/background.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cleanmap::perception {
namespace {

TEST(BackgroundTest, ReturnsAreJudgedWhereTheyAreInTheMap) {
  // The sensor at (10, 5), 0.8 m up, turned to face +y: its x axis is the map's y.
  Eigen::Isometry3d map_from_sensor = Eigen::Isometry3d::Identity();
  map_from_sensor.translation() = Eigen::Vector3d(10.0, 5.0, 0.8);
  map_from_sensor.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  // Structure: a wall along y = 8.
  const IsStructure wall = [](double, double y) { return std::abs(y - 8.0) < 0.05; };
  const LidarCloud cloud = {{3.0f, 0.0f, 0.2f, 40.0f},   // (10, 8): on the wall
                            {3.0f, 2.0f, -0.5f, 40.0f},  // (8, 8): on the wall, lower down
                            {2.5f, 0.0f, 0.2f, 10.0f},   // (10, 7.5): in front of it
                            {0.0f, 3.0f, 0.2f, 10.0f}};  // (7, 5): elsewhere
  const LidarCloud kept = WithoutStructure(cloud, map_from_sensor, wall);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_FLOAT_EQ(kept[0].x, 2.5f);  // in the sensor frame still
  EXPECT_FLOAT_EQ(kept[1].y, 3.0f);
  EXPECT_EQ(WithoutStructure(cloud, map_from_sensor, [](double, double) { return false; }).size(),
            4u);
}

}  // namespace
}  // namespace cleanmap::perception

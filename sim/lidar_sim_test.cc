#include "sim/lidar_sim.h"

#include <gtest/gtest.h>

#include "geometry/frames.h"

namespace cleanmap::sim {
namespace {

TEST(LidarSimTest, SeesAPersonAndTheWallsFromTheSensorPose) {
  World world;
  world.boxes.push_back({{9.8, -20, 0}, {10.2, 20, 3}, 90.0f, true});  // a wall at x = 10
  world.people.push_back({1, 5.0, 2.0, 0.25, 1.75});
  geometry::Extrinsics mount;
  mount.translation = {0.0, 0.0, 1.2};
  const geometry::Pose2D pose{1.0, 2.0, 0.0};  // robot at (1, 2) facing +x
  const auto cloud = RenderVlp16(world, geometry::MapFromSensor(pose, mount), {}, 1);
  EXPECT_GT(cloud.size(), 15000u);  // beams above the walls see nothing (no ceiling)
  int person = 0, wall = 0;
  for (const auto& p : cloud) {
    // Straight ahead the person 4 m away (front surface 3.75 m); beside them the wall, 8.8 m.
    if (p.z > -1.0 && p.z < 0.4) {
      person += std::abs(p.y) < 0.2 && std::abs(p.x - 3.75) < 0.1;
      wall += p.y > 1.0 && p.y < 2.0 && std::abs(p.x - 8.8) < 0.1;
    }
  }
  EXPECT_GT(person, 10);
  EXPECT_GT(wall, 0);
  // The floor lies 1.2 m below the sensor.
  int floor = 0;
  for (const auto& p : cloud) floor += std::abs(p.z + 1.2f) < 0.05f;
  EXPECT_GT(floor, 5000);
}

}  // namespace
}  // namespace cleanmap::sim

#include "sim/lidar_sim.h"

#include <gtest/gtest.h>

#include <random>

#include "geometry/frames.h"
#include "perception/lidar/human_detector.h"
#include "sim/ray_cast.h"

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

// What the shipped FLOBOT model, trained on real people, makes of simulated ones: the share of
// people alone in an empty hall, 2.5-12 m from a lidar at 0.8 m, whose cluster it calls a person.
// (What makes the difference is mostly the spread of the returns' intensity, which the model's 25
// histogram bins and intensity statistics weigh: returns of 25 +- 5 uniformly, as the simulator
// once drew every person, are recognised about half the time at these ranges.)
double ShareRecognised(bool bodies) {
  const perception::HumanDetector detector{perception::HumanDetectorConfig{}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int recognised = 0, people = 0;
  for (int k = 0; k < 40; ++k) {
    const double r = 2.5 + 9.5 * unit(rng), bearing = 2 * M_PI * unit(rng);
    const double x = r * std::cos(bearing), y = r * std::sin(bearing);
    BodyPose pose;
    pose.heading = 2 * M_PI * unit(rng);
    pose.swing = 0.3 * std::sin(2 * M_PI * unit(rng));
    WorldPerson body =
        PersonWithBody(1, x, y, 0.17 + 0.08 * unit(rng), 1.55 + 0.35 * unit(rng), pose);
    body.torso_reflectivity = static_cast<float>(5 + 75 * unit(rng));
    body.legs_reflectivity = static_cast<float>(5 + 45 * unit(rng));
    body.arms_reflectivity = static_cast<float>(30 + 20 * unit(rng));
    body.head_reflectivity = static_cast<float>(10 + 30 * unit(rng));
    World world;
    world.people.push_back(bodies ? body : WorldPerson{1, x, y, 0.22, body.height});
    Eigen::Isometry3d lidar = Eigen::Isometry3d::Identity();
    lidar.translation() = Eigen::Vector3d(0, 0, 0.8);
    ++people;
    for (const auto& c : detector.Candidates(RenderVlp16(world, lidar, {}, k), 0.8f)) {
      if (std::hypot(c.centroid.x() - x, c.centroid.y() - y) < 0.5 && c.is_person) {
        ++recognised;
        break;
      }
    }
  }
  return static_cast<double>(recognised) / people;
}

TEST(LidarSimTest, TheShippedModelRecognisesSimulatedBodies) {
  EXPECT_GE(ShareRecognised(true), 0.9);
  EXPECT_GE(ShareRecognised(false), 0.7);  // plain cylinders of one cloth, most of the time
}

}  // namespace
}  // namespace cleanmap::sim

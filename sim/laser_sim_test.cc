#include "sim/laser_sim.h"

#include <gtest/gtest.h>

#include <iostream>

#include "geometry/frames.h"
#include "perception/laser/leg_detector.h"
#include "sim/crowd.h"
#include "sim/ray_cast.h"

namespace cleanmap::sim {
namespace {

geometry::Extrinsics LaserMount() {
  geometry::Extrinsics mount;
  mount.translation = {0.4, 0.0, 0.15};
  return mount;
}

TEST(LaserSimTest, SeesLegsNotTorsosAndTheWallBehind) {
  World world;
  world.boxes.push_back({{9.8, -20, 0}, {10.2, 20, 3}, 90.0f, true});       // a wall at x = 10
  world.boxes.push_back({{3.0, 3.0, 1.0}, {4.0, 4.0, 2.0}, 90.0f, false});  // above the plane
  world.people.push_back(PersonWithLegs(1, 3.4, 0.0, 0.0, 0.25, 1.75, 0.22));
  const geometry::Pose2D pose{0.0, 0.0, 0.0};
  const auto scan = RenderScan2d(world, geometry::MapFromSensor(pose, LaserMount()), {}, 1);
  ASSERT_EQ(scan.ranges.size(), 768u);
  int leg_returns = 0, wall_returns = 0, torso_returns = 0;
  for (size_t k = 0; k < scan.ranges.size(); ++k) {
    if (!scan.Valid(k)) continue;
    const Eigen::Vector2d p = scan.Point(k) + Eigen::Vector2d(0.4, 0.0);  // robot frame
    // The legs at (3.4, +-0.11), radius 0.07; the torso (radius 0.25) is above the plane.
    leg_returns += std::abs(p.x() - 3.4) < 0.1 && std::abs(std::abs(p.y()) - 0.11) < 0.09;
    torso_returns += std::abs(p.x() - 3.15) < 0.03 && std::abs(p.y()) < 0.02;
    wall_returns += std::abs(p.x() - 9.8) < 0.02;
  }
  EXPECT_GT(leg_returns, 10);   // about 7 beams per leg at 3 m
  EXPECT_EQ(torso_returns, 0);  // between the legs the beam passes to the wall
  EXPECT_GT(wall_returns, 100);
  // Straight behind the robot (outside the 270 degree field of view) nothing is measured.
  EXPECT_FALSE(scan.Valid(0) && scan.Angle(0) < -M_PI + 0.7);
}

TEST(LaserSimTest, TheShippedLegForestFindsSimulatedPeople) {
  const perception::LegDetector detector(perception::LegDetectorConfig{});
  // A supermarket at lunch time: people within 6 m whose centre the laser can see (legs may still
  // hide each other, or a trolley a walker's legs). Measured: about half of them found per scan,
  // no phantoms; the tracker fills the gaps over time.
  const SiteLayout shop = MakeSiteLayout("supermarket");
  const double t0 = 1796598000 + 12 * 3600;  // Monday 12:00 Rome
  const auto people = SimulateCrowd(shop, t0, t0 + 300, "Europe/Rome", {}, 11);
  int visible = 0, found = 0, detections = 0, phantoms = 0;
  for (int k = 0; k < 100; ++k) {
    const double t = t0 + 60 + 2.0 * k;
    const World world = WorldAt(shop, people, t);
    const geometry::Pose2D robot{shop.robot_route[0].x() + 0.1 * k, shop.robot_route[0].y(), 0};
    const auto map_from_laser = geometry::MapFromSensor(robot, LaserMount());
    const auto scan = RenderScan2d(world, map_from_laser, {}, static_cast<unsigned>(k));
    const auto found_people = detector.DetectPeople(scan);
    detections += static_cast<int>(found_people.size());
    std::vector<Eigen::Vector2d> positions;
    for (const auto& p : found_people) {
      const Eigen::Vector3d m = map_from_laser * Eigen::Vector3d(p.position.x(), p.position.y(), 0);
      positions.emplace_back(m.x(), m.y());
    }
    for (const auto& p : world.people) {
      const Eigen::Vector3d local =
          map_from_laser.inverse() * Eigen::Vector3d(p.x, p.y, map_from_laser.translation().z());
      if (local.head<2>().norm() > 6.0 || local.x() < 0.3) continue;
      // In sight: the ray to the person's centre hits one of their legs first.
      const Eigen::Vector3d o = map_from_laser.translation();
      const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, o.z()) - o;
      bool blocked = false;
      for (const auto& b : world.boxes) {
        const auto t_box = RayBox(o, d, b);
        blocked |= t_box && *t_box < 0.9;
      }
      if (blocked) continue;
      ++visible;
      bool hit = false;
      for (const auto& q : positions) hit |= (q - Eigen::Vector2d(p.x, p.y)).norm() < 0.4;
      found += hit;
    }
    for (const auto& q : positions) {
      bool near_someone = false;
      for (const auto& p : world.people) {
        near_someone |= (q - Eigen::Vector2d(p.x, p.y)).norm() < 0.6;
      }
      phantoms += !near_someone;
    }
  }
  std::cout << "simulated people in sight " << visible << ", found " << found << "; detections "
            << detections << ", phantoms " << phantoms << "\n";
  ASSERT_GT(visible, 30);
  EXPECT_GT(found, visible * 2 / 5);
  EXPECT_LT(phantoms, detections / 10 + 2);
}

}  // namespace
}  // namespace cleanmap::sim

// The simulated world, in the map frame (metres, z up, floor at z = 0): axis-aligned boxes for
// walls, shelves, counters and racks (and the trolleys and luggage people move); people as
// vertical cylinders at a given time, optionally with two legs below the hip, which is what a
// 2D laser at leg height sees.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace cleanmap::sim {

struct WorldBox {
  Eigen::Vector3d min, max;
  float intensity = 70.0f;  // lidar return intensity of the material
  bool wall = false;        // walls and fixed structure (the static map's truth)
};

struct WorldPerson {
  int id = 0;
  double x = 0, y = 0;
  double radius = 0.25, height = 1.75;
  // With legs: below hip_height the body is two leg cylinders; above it the torso cylinder.
  bool legs = false;
  double hip_height = 0.8, leg_radius = 0.07;
  Eigen::Vector2d left_leg = Eigen::Vector2d::Zero(), right_leg = Eigen::Vector2d::Zero();
  double reach = 0.0;  // with legs: how far from (x, y) any part of the body extends
};

// The person standing at (x, y) facing `heading` (rad), legs apart sideways by `stance` and
// swung along the heading by `swing` (metres, + moves the left leg forward).
WorldPerson PersonWithLegs(int id, double x, double y, double heading, double radius, double height,
                           double stance = 0.2, double swing = 0.0);

struct World {
  std::vector<WorldBox> boxes;
  std::vector<WorldPerson> people;
};

}  // namespace cleanmap::sim

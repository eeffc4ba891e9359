// The simulated world, in the map frame (metres, z up, floor at z = 0): axis-aligned boxes for
// walls, shelves, counters and racks (and the trolleys and luggage people move); people at a
// given time, as a vertical cylinder (for tests of geometry alone), a cylinder on two legs, or a
// body: two legs, a torso wider across the shoulders than it is deep, two arms and a head, which
// is what a 3D lidar trained on real people recognises and a 2D laser at leg height sees.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace cleanmap::sim {

struct WorldBox {
  Eigen::Vector3d min, max;
  float intensity = 70.0f;  // lidar return intensity of the material
  bool wall = false;        // walls and fixed structure (the static map's truth)
  // Turned by this much (rad) about the vertical through its centre: a trolley pushed at any
  // heading. min and max are its extents before turning.
  double yaw = 0.0;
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
  // With a body (legs too): above the hips an elliptical torso up to the shoulders, `radius`
  // across and torso_depth along `heading`; arms hanging from the shoulders down to the hands;
  // the neck and head above.
  bool body = false;
  double heading = 0.0;
  double torso_depth = 0.13, shoulder_height = 1.43;
  double arm_radius = 0.045, hand_height = 0.8;
  Eigen::Vector2d left_arm = Eigen::Vector2d::Zero(), right_arm = Eigen::Vector2d::Zero();
  double head_radius = 0.09;
  // Lidar reflectivity (0-100, the VLP-16's diffuse scale) of what each part wears: real
  // clothes, skin and hair differ, so a person's returns spread over a wide range.
  float legs_reflectivity = 25.0f, torso_reflectivity = 25.0f;
  float arms_reflectivity = 25.0f, head_reflectivity = 25.0f;
};

// The person standing at (x, y) facing `heading` (rad), legs apart sideways by `stance` and
// swung along the heading by `swing` (metres, + moves the left leg forward).
WorldPerson PersonWithLegs(int id, double x, double y, double heading, double radius, double height,
                           double stance = 0.2, double swing = 0.0);

// How a body stands or walks at one moment.
struct BodyPose {
  double heading = 0.0;  // rad, where they face
  double stance = 0.2;   // m, legs apart sideways
  double swing = 0.0;    // m, + moves the left leg (and the right arm) forward
  bool pushing = false;  // both hands forward on a trolley's handle
};

// A body `height` tall with shoulders 2 * half_width wide, its proportions those of an adult (a
// child's are scaled from theirs): hips at 0.47, shoulders at 0.82 and the chin at 0.87 of the
// height.
WorldPerson PersonWithBody(int id, double x, double y, double half_width, double height,
                           const BodyPose& pose);

struct World {
  std::vector<WorldBox> boxes;
  std::vector<WorldPerson> people;
};

}  // namespace cleanmap::sim

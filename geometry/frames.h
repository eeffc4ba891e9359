// Coordinate frames shared by the perception pipelines.
//
//   sensor --(extrinsics: fixed, from calibration)--> robot (base_link) --(pose)--> map
//
// The robot frame is x forward, y left, z up, origin on the floor below the rotation centre. The
// map frame is the site's: metres, x right, y up (north on the map), z up, floor at z = 0. A robot
// pose is planar (x, y, yaw) because the scrubber drives on a floor; sensor extrinsics are full 3D
// (a tilted floor camera, a lidar mounted high).
#pragma once

#include <Eigen/Geometry>

#include "geometry/pose.h"

namespace cleanmap::geometry {

// Sensor pose in the robot frame: translation (m) and roll, pitch, yaw (rad, applied as
// Rz(yaw) * Ry(pitch) * Rx(roll), the ROS/URDF convention).
struct Extrinsics {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
};

Eigen::Isometry3d RobotFromSensor(const Extrinsics& extrinsics);
Eigen::Isometry3d MapFromRobot(const Pose2D& pose);
inline Eigen::Isometry3d MapFromSensor(const Pose2D& pose, const Extrinsics& extrinsics) {
  return MapFromRobot(pose) * RobotFromSensor(extrinsics);
}

}  // namespace cleanmap::geometry

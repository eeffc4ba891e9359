#include "geometry/frames.h"

namespace cleanmap::geometry {

Eigen::Isometry3d RobotFromSensor(const Extrinsics& e) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.translate(e.translation);
  transform.rotate(Eigen::AngleAxisd(e.yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(e.pitch, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(e.roll, Eigen::Vector3d::UnitX()));
  return transform;
}

Eigen::Isometry3d MapFromRobot(const Pose2D& pose) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.translate(Eigen::Vector3d(pose.x, pose.y, 0.0));
  transform.rotate(Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()));
  return transform;
}

}  // namespace cleanmap::geometry

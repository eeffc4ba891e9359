#include "geometry/frames.h"

#include <cmath>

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

double WrapAngle(double radians) {
  double wrapped = std::remainder(radians, 2.0 * M_PI);
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

Pose2D InterpolatePose(const Pose2D& a, double ta, const Pose2D& b, double tb, double t) {
  if (!(tb > ta)) return a;
  const double f = (t - ta) / (tb - ta);
  return {a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f,
          WrapAngle(a.yaw + WrapAngle(b.yaw - a.yaw) * f)};
}

}  // namespace cleanmap::geometry

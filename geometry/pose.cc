#include "geometry/pose.h"

#include <algorithm>
#include <cmath>

namespace cleanmap::geometry {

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

Pose2D PoseAt(std::span<const StampedPose> trajectory, double t) {
  const auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                                   [](const StampedPose& p, double v) { return p.t < v; });
  if (it == trajectory.begin()) return it->pose();
  if (it == trajectory.end()) return trajectory.back().pose();
  const StampedPose& a = *(it - 1);
  return InterpolatePose(a.pose(), a.t, it->pose(), it->t, t);
}

}  // namespace cleanmap::geometry

#include "sim/ray_cast.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cleanmap::sim {

WorldPerson PersonWithLegs(int id, double x, double y, double heading, double radius, double height,
                           double stance, double swing) {
  WorldPerson p{id, x, y, radius, height};
  p.legs = true;
  p.hip_height = 0.46 * height;
  const Eigen::Vector2d forward(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d left(-forward.y(), forward.x());
  const Eigen::Vector2d centre(x, y);
  p.left_leg = centre + 0.5 * stance * left + 0.5 * swing * forward;
  p.right_leg = centre - 0.5 * stance * left - 0.5 * swing * forward;
  p.reach = std::max(radius, 0.5 * std::hypot(stance, swing) + p.leg_radius);
  return p;
}

std::optional<double> RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                             const WorldBox& box) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::max();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < box.min[a] || o[a] > box.max[a]) return std::nullopt;
      continue;
    }
    double near = (box.min[a] - o[a]) / d[a], far = (box.max[a] - o[a]) / d[a];
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1) return std::nullopt;
  }
  return t0 > 1e-4 ? std::optional<double>(t0) : std::nullopt;
}

std::optional<double> RayVerticalCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                          double cx, double cy, double r, double z0, double z1) {
  const double ox = o.x() - cx, oy = o.y() - cy;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a < 1e-12) return std::nullopt;
  const double b = 2 * (ox * d.x() + oy * d.y());
  const double c = ox * ox + oy * oy - r * r;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return std::nullopt;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  if (t <= 1e-4) return std::nullopt;
  const double z = o.z() + t * d.z();
  if (z < z0 || z > z1) return std::nullopt;
  return t;
}

bool RayMayHitPerson(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const WorldPerson& p) {
  const double bound = p.legs ? p.reach : p.radius;
  const double cx = p.x - o.x(), cy = p.y - o.y();
  const double planar2 = d.x() * d.x() + d.y() * d.y();
  if (planar2 < 1e-12) return false;
  const double cross = d.x() * cy - d.y() * cx;
  if (cross * cross > bound * bound * planar2) return false;
  return d.x() * cx + d.y() * cy >= -bound * std::sqrt(planar2);
}

std::optional<double> RayPerson(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                const WorldPerson& p) {
  if (!RayMayHitPerson(o, d, p)) return std::nullopt;
  if (!p.legs) return RayVerticalCylinder(o, d, p.x, p.y, p.radius, 0.0, p.height);
  std::optional<double> best =
      RayVerticalCylinder(o, d, p.x, p.y, p.radius, p.hip_height, p.height);
  for (const Eigen::Vector2d& leg : {p.left_leg, p.right_leg}) {
    const auto t = RayVerticalCylinder(o, d, leg.x(), leg.y(), p.leg_radius, 0.0, p.hip_height);
    if (t && (!best || *t < *best)) best = t;
  }
  return best;
}

}  // namespace cleanmap::sim

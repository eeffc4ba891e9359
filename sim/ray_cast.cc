#include "sim/ray_cast.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cleanmap::sim {

// A body's chin, as a share of its height (world.h).
constexpr double kChinShare = 0.87;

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

WorldPerson PersonWithBody(int id, double x, double y, double half_width, double height,
                           const BodyPose& pose) {
  WorldPerson p =
      PersonWithLegs(id, x, y, pose.heading, half_width, height, pose.stance, pose.swing);
  const double scale = height / 1.75;
  p.body = true;
  p.heading = pose.heading;
  p.hip_height = 0.47 * height;
  p.leg_radius = 0.07 * std::sqrt(scale);
  p.torso_depth = 0.55 * half_width;
  p.shoulder_height = 0.82 * height;
  p.hand_height = 0.45 * height;
  p.arm_radius = 0.045 * scale;
  p.head_radius = 0.095 * scale;
  const Eigen::Vector2d forward(std::cos(pose.heading), std::sin(pose.heading));
  const Eigen::Vector2d left(-forward.y(), forward.x());
  const Eigen::Vector2d centre(x, y);
  const double side = half_width + p.arm_radius;
  // Arms swing against the legs; pushing, both are forward, a little inside the shoulders.
  const double arm_swing = pose.pushing ? 0.0 : -0.6 * pose.swing;
  const double arm_forward = pose.pushing ? 0.3 * scale : 0.0;
  const double arm_side = pose.pushing ? half_width - p.arm_radius : side;
  p.left_arm = centre + arm_side * left + (arm_forward + 0.5 * arm_swing) * forward;
  p.right_arm = centre - arm_side * left + (arm_forward - 0.5 * arm_swing) * forward;
  p.reach = std::max({p.reach, (p.left_arm - centre).norm() + p.arm_radius,
                      (p.right_arm - centre).norm() + p.arm_radius});
  return p;
}

namespace {

// The ray in the frame of a turned box (about its centre), which stays axis-aligned there.
WorldBox Unturned(const WorldBox& box, Eigen::Vector3d& o, Eigen::Vector3d& d) {
  const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
  const double c = std::cos(-box.yaw), s = std::sin(-box.yaw);
  auto turn = [&](const Eigen::Vector3d& v) {
    return Eigen::Vector3d(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
  };
  o = turn(o - centre) + centre;
  d = turn(d);
  WorldBox unturned = box;
  unturned.yaw = 0.0;
  return unturned;
}

}  // namespace

std::optional<double> RayBox(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             const WorldBox& turned) {
  Eigen::Vector3d o = origin, d = direction;
  const WorldBox box = turned.yaw == 0.0 ? turned : Unturned(turned, o, d);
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

std::optional<double> RaySolidVerticalCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                               double cx, double cy, double r, double z0,
                                               double z1) {
  const double ox = o.x() - cx, oy = o.y() - cy;
  const double a = d.x() * d.x() + d.y() * d.y();
  const double c = ox * ox + oy * oy - r * r;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double t_in = -kInf, t_out = kInf;
  if (a >= 1e-12) {
    const double b = 2 * (ox * d.x() + oy * d.y());
    const double disc = b * b - 4 * a * c;
    if (disc < 0) return std::nullopt;
    t_in = (-b - std::sqrt(disc)) / (2 * a);
    t_out = (-b + std::sqrt(disc)) / (2 * a);
  } else if (c > 0) {
    return std::nullopt;  // vertical, outside the circle
  }
  if (std::abs(d.z()) >= 1e-12) {
    const double s0 = (z0 - o.z()) / d.z(), s1 = (z1 - o.z()) / d.z();
    t_in = std::max(t_in, std::min(s0, s1));
    t_out = std::min(t_out, std::max(s0, s1));
  } else if (o.z() < z0 || o.z() > z1) {
    return std::nullopt;
  }
  if (t_in > t_out || t_in <= 1e-4) return std::nullopt;
  return t_in;
}

std::optional<double> RayVerticalEllipticCylinder(const Eigen::Vector3d& o,
                                                  const Eigen::Vector3d& d, double cx, double cy,
                                                  double heading, double along, double across,
                                                  double z0, double z1) {
  // In the ellipse's own axes, scaled to a unit circle: the ray parameter t is unchanged.
  const double c = std::cos(heading), s = std::sin(heading);
  const double ox = o.x() - cx, oy = o.y() - cy;
  const Eigen::Vector3d o_unit((c * ox + s * oy) / along, (-s * ox + c * oy) / across, o.z());
  const Eigen::Vector3d d_unit((c * d.x() + s * d.y()) / along, (-s * d.x() + c * d.y()) / across,
                               d.z());
  return RayVerticalCylinder(o_unit, d_unit, 0.0, 0.0, 1.0, z0, z1);
}

bool RayMayHitPerson(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const WorldPerson& p) {
  const double bound = p.legs || p.body ? p.reach : p.radius;
  const double cx = p.x - o.x(), cy = p.y - o.y();
  const double planar2 = d.x() * d.x() + d.y() * d.y();
  if (planar2 < 1e-12) return false;
  const double cross = d.x() * cy - d.y() * cx;
  if (cross * cross > bound * bound * planar2) return false;
  return d.x() * cx + d.y() * cy >= -bound * std::sqrt(planar2);
}

std::optional<double> RayPerson(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                const WorldPerson& p, float* reflectivity) {
  if (!RayMayHitPerson(o, d, p)) return std::nullopt;
  std::optional<double> best;
  float hit_reflectivity = p.torso_reflectivity;
  auto nearest = [&](std::optional<double> t, float part) {
    if (t && (!best || *t < *best)) best = t, hit_reflectivity = part;
  };
  if (!p.legs) {
    nearest(RayVerticalCylinder(o, d, p.x, p.y, p.radius, 0.0, p.height), p.torso_reflectivity);
  } else {
    for (const Eigen::Vector2d& leg : {p.left_leg, p.right_leg}) {
      nearest(RayVerticalCylinder(o, d, leg.x(), leg.y(), p.leg_radius, 0.0, p.hip_height),
              p.legs_reflectivity);
    }
  }
  if (p.legs && !p.body) {
    nearest(RayVerticalCylinder(o, d, p.x, p.y, p.radius, p.hip_height, p.height),
            p.torso_reflectivity);
  }
  if (p.body) {
    nearest(RayVerticalEllipticCylinder(o, d, p.x, p.y, p.heading, p.torso_depth, p.radius,
                                        p.hip_height, p.shoulder_height),
            p.torso_reflectivity);
    for (const Eigen::Vector2d& arm : {p.left_arm, p.right_arm}) {
      nearest(RayVerticalCylinder(o, d, arm.x(), arm.y(), p.arm_radius, p.hand_height,
                                  p.shoulder_height),
              p.arms_reflectivity);
    }
    const double chin = kChinShare * p.height;
    nearest(RayVerticalCylinder(o, d, p.x, p.y, 0.55 * p.head_radius, p.shoulder_height, chin),
            p.head_reflectivity);
    nearest(RayVerticalCylinder(o, d, p.x, p.y, p.head_radius, chin, p.height),
            p.head_reflectivity);
  }
  if (best && reflectivity) *reflectivity = hit_reflectivity;
  return best;
}

std::optional<double> RayPersonHead(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                    const WorldPerson& p) {
  if (!p.body) return std::nullopt;
  return RaySolidVerticalCylinder(o, d, p.x, p.y, p.head_radius, kChinShare * p.height, p.height);
}

}  // namespace cleanmap::sim

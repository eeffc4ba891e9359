#include "sim/forward_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "sim/ray_cast.h"

namespace cleanmap::sim {
namespace {

using Rgb = Eigen::Vector3d;

// A colour of its own for each garment: from the person and the part's reflectivity (which is
// what tells a person's garments apart in the world), bright as the cloth is reflective.
Rgb GarmentColour(int person, float reflectivity) {
  uint32_t h = static_cast<uint32_t>(person) * 2654435761u ^
               static_cast<uint32_t>(std::lround(reflectivity * 10)) * 40503u;
  h ^= h >> 15;
  h *= 2246822519u;
  h ^= h >> 13;
  const double value = 50 + 1.7 * std::clamp<double>(reflectivity, 0, 100);  // 50..220
  const Rgb hue((h & 0xff) / 255.0, ((h >> 8) & 0xff) / 255.0, ((h >> 16) & 0xff) / 255.0);
  return value * (0.45 * Rgb::Ones() + 0.55 * hue);
}

const Rgb kSkin(196, 150, 122);
const Rgb kFloor(182, 176, 160);

Rgb BoxColour(const WorldBox& box) {
  const double v = 60 + 1.5 * std::clamp<double>(box.intensity, 0, 100);
  return box.wall ? Rgb(v, v, 0.95 * v) : Rgb(0.9 * v, 0.75 * v, 0.6 * v);
}

struct Hit {
  double t = std::numeric_limits<double>::max();  // along the ray, whose optical z is 1: depth
  Rgb colour = Rgb::Zero();
};

// What can be hit: boxes whose footprint's circle is within range.
std::vector<const WorldBox*> NearBoxes(const World& world, const Eigen::Vector3d& origin,
                                       double range) {
  std::vector<const WorldBox*> boxes;
  for (const WorldBox& b : world.boxes) {
    const Eigen::Vector2d centre = 0.5 * (b.min + b.max).head<2>();
    const double radius = 0.5 * (b.max - b.min).head<2>().norm();
    if ((centre - origin.head<2>()).norm() - radius < range) boxes.push_back(&b);
  }
  return boxes;
}

bool MayHitBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const WorldBox& b) {
  const Eigen::Vector2d c = 0.5 * (b.min + b.max).head<2>() - o.head<2>();
  const double r = 0.5 * (b.max - b.min).head<2>().norm();
  const double planar = d.head<2>().norm();
  if (planar < 1e-12) return true;
  const double cross = d.x() * c.y() - d.y() * c.x();
  return std::abs(cross) <= r * planar && d.head<2>().dot(c) >= -r * planar;
}

Hit CastRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
            const std::vector<const WorldBox*>& boxes,
            const std::vector<const WorldPerson*>& people) {
  Hit hit;
  if (d.z() < -1e-9) hit = {-o.z() / d.z(), kFloor};
  for (const WorldBox* b : boxes) {
    if (const auto t = RayBox(o, d, *b); t && *t < hit.t) hit = {*t, BoxColour(*b)};
  }
  for (const WorldPerson* p : people) {
    float part = 0;
    if (const auto t = RayPerson(o, d, *p, &part); t && *t < hit.t) {
      const bool head = p->body && o.z() + *t * d.z() > p->shoulder_height + 0.04;
      hit = {*t, head ? kSkin : GarmentColour(p->id, part)};
    }
    if (const auto t = RayPersonHead(o, d, *p); t && *t < hit.t) hit = {*t, kSkin};
  }
  return hit;
}

}  // namespace

perception::CameraIntrinsics ForwardIntrinsics(int width) {
  const double s = width / 640.0;
  return {525.0 * s, 525.0 * s, (width - 1) / 2.0, (width * 3 / 4 - 1) / 2.0};
}

ForwardFrame RenderForwardCamera(const World& world, const Eigen::Isometry3d& map_from_camera,
                                 const ForwardCameraConfig& c, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  ForwardFrame frame{perception::DepthImage(c.width, c.height),
                     perception::ColorImage(c.width, c.height)};
  const Eigen::Vector3d o = map_from_camera.translation();
  const Eigen::Matrix3d map_from_optical = map_from_camera.linear() * perception::BodyFromOptical();
  const std::vector<const WorldBox*> near = NearBoxes(world, o, c.max_range_m);
  const auto& k = c.intrinsics;
  std::vector<const WorldBox*> boxes;
  std::vector<const WorldPerson*> people;
  for (int u = 0; u < c.width; ++u) {
    // Every ray of a column of a level camera has one horizontal direction: what it may hit is
    // found once per column (with a tilted camera, the centre row's is a fair guess only, so
    // then everything is tried).
    const Eigen::Vector3d column = map_from_optical * Eigen::Vector3d((u - k.cx) / k.fx, 0, 1);
    const bool level = std::abs(map_from_optical(2, 2)) < 1e-9;
    boxes.clear();
    people.clear();
    for (const WorldBox* b : near) {
      if (!level || MayHitBox(o, column, *b)) boxes.push_back(b);
    }
    for (const WorldPerson& p : world.people) {
      if (!level || RayMayHitPerson(o, column, p)) people.push_back(&p);
    }
    for (int v = 0; v < c.height; ++v) {
      const Eigen::Vector3d d =
          map_from_optical * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1);
      const Hit hit = CastRay(o, d, boxes, people);
      if (hit.t > c.max_range_m) continue;
      const double z = hit.t + (c.depth_noise ? c.noise.Sigma(hit.t) * unit(rng) : 0.0);
      frame.depth.At(u, v) = static_cast<uint16_t>(std::clamp(std::lround(z * 1000), 1L, 65535L));
      const double shade = 1.0 - 0.03 * hit.t;  // the lamps are overhead, nearer things brighter
      for (int ch = 0; ch < 3; ++ch) {
        const double value = shade * hit.colour[ch] + c.colour_noise * unit(rng);
        frame.color.At(u, v, ch) = static_cast<uint8_t>(std::clamp(std::lround(value), 0L, 255L));
      }
    }
  }
  return frame;
}

}  // namespace cleanmap::sim

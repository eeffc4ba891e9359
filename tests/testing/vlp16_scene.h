// A VLP-16 ray-cast of a generated indoor scene, for tests and benchmarks: 16 beams from -15 to
// +15 degrees every 2 degrees, one firing every 0.2 degrees of azimuth (28,800 rays), over a floor,
// the walls of a hall, shelves (boxes) and people (vertical cylinders), with Gaussian range noise
// and material-dependent intensity. The ground truth is each person's box.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "perception/lidar/lidar_types.h"

namespace cleanmap::testing {

struct ScenePerson {
  float x, y;            // foot position in the sensor frame, metres
  float radius = 0.25f;  // body as a cylinder
  float height = 1.75f;
};

struct SceneBox {  // axis-aligned: shelves, counters, trolleys
  Eigen::Vector3f min, max;
  float intensity = 70.0f;
};

struct SceneConfig {
  float sensor_height = 1.2f;  // lidar above the floor
  float hall_half_x = 20.0f, hall_half_y = 12.0f, hall_height = 5.0f;
  std::vector<ScenePerson> people;
  std::vector<SceneBox> boxes;
  float range_noise = 0.01f;  // metres, 1 sigma
  float azimuth_step_deg = 0.2f;
  unsigned seed = 1;
};

inline std::optional<float> RayBox(const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                                   const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  float t0 = 0.0f, t1 = std::numeric_limits<float>::max();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-9f) {
      if (o[a] < lo[a] || o[a] > hi[a]) return std::nullopt;
      continue;
    }
    float near = (lo[a] - o[a]) / d[a], far = (hi[a] - o[a]) / d[a];
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1) return std::nullopt;
  }
  return t0 > 1e-4f ? std::optional<float>(t0) : std::nullopt;
}

inline std::optional<float> RayCylinder(const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                                        const ScenePerson& p, float floor_z) {
  const float ox = o.x() - p.x, oy = o.y() - p.y;
  const float a = d.x() * d.x() + d.y() * d.y();
  if (a < 1e-12f) return std::nullopt;
  const float b = 2 * (ox * d.x() + oy * d.y());
  const float c = ox * ox + oy * oy - p.radius * p.radius;
  const float disc = b * b - 4 * a * c;
  if (disc < 0) return std::nullopt;
  const float t = (-b - std::sqrt(disc)) / (2 * a);
  if (t <= 1e-4f) return std::nullopt;
  const float z = o.z() + t * d.z();
  if (z < floor_z || z > floor_z + p.height) return std::nullopt;
  return t;
}

// Points in the sensor frame (origin at the lidar, floor at z = -sensor_height).
inline perception::LidarCloud RenderVlp16(const SceneConfig& scene) {
  std::mt19937 rng(scene.seed);
  std::normal_distribution<float> noise(0.0f, scene.range_noise);
  std::uniform_real_distribution<float> jitter(-5.0f, 5.0f);
  const float floor_z = -scene.sensor_height;
  const Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  const Eigen::Vector3f hall_lo(-scene.hall_half_x, -scene.hall_half_y, floor_z);
  const Eigen::Vector3f hall_hi(scene.hall_half_x, scene.hall_half_y, floor_z + scene.hall_height);
  perception::LidarCloud cloud;
  const int firings = static_cast<int>(std::lround(360.0f / scene.azimuth_step_deg));
  cloud.reserve(static_cast<size_t>(firings) * 16);
  for (int f = 0; f < firings; ++f) {
    const float azimuth = float(f) * scene.azimuth_step_deg * float(M_PI) / 180.0f;
    for (int beam = 0; beam < 16; ++beam) {
      const float elevation = (-15.0f + 2.0f * float(beam)) * float(M_PI) / 180.0f;
      const Eigen::Vector3f d(std::cos(elevation) * std::cos(azimuth),
                              std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      float best = std::numeric_limits<float>::max(), intensity = 0.0f;
      // Inside the hall: the ray leaves through a wall, the floor or the ceiling.
      for (int a = 0; a < 3; ++a) {
        if (std::abs(d[a]) < 1e-9f) continue;
        const float t = ((d[a] > 0 ? hall_hi[a] : hall_lo[a]) - origin[a]) / d[a];
        if (t > 0 && t < best) {
          best = t;
          intensity = a == 2 && d[a] < 0 ? 8.0f : 90.0f;  // floor dark, walls bright
        }
      }
      for (const SceneBox& box : scene.boxes) {
        if (const auto t = RayBox(origin, d, box.min, box.max); t && *t < best) {
          best = *t;
          intensity = box.intensity;
        }
      }
      for (const ScenePerson& p : scene.people) {
        if (const auto t = RayCylinder(origin, d, p, floor_z); t && *t < best) {
          best = *t;
          intensity = 25.0f;  // clothes
        }
      }
      if (best > 100.0f) continue;  // the VLP-16's range
      const float r = best + noise(rng);
      const Eigen::Vector3f p = d * r;
      cloud.push_back({p.x(), p.y(), p.z(), std::max(0.0f, intensity + jitter(rng))});
    }
  }
  return cloud;
}

// A supermarket-like scene: shelf rows, wall shelves, a trolley, and eight people, none hiding
// another, at oblique bearings and at ranges inside the rings. (The reference volume filter asks
// for 0.2 m of box extent along both sensor axes; a person straight down an axis at range shows
// less depth than that, so such people are left to scenes that test the filter itself.)
inline SceneConfig SupermarketScene(unsigned seed = 1) {
  SceneConfig scene;
  scene.seed = seed;
  scene.hall_half_y = 16.0f;
  const float floor_z = -scene.sensor_height;
  // Shelf rows with a cross aisle (|y| < 1.5 m) through them, and shelves along two walls.
  for (float x : {-14.0f, 14.0f}) {
    for (float y0 : {-9.0f, 1.5f}) {
      scene.boxes.push_back({Eigen::Vector3f(x - 0.5f, y0, floor_z),
                             Eigen::Vector3f(x + 0.5f, y0 + 7.5f, floor_z + 1.8f), 70.0f});
    }
  }
  for (float y : {-10.5f, 10.5f}) {
    scene.boxes.push_back({Eigen::Vector3f(-6.0f, y - 0.3f, floor_z),
                           Eigen::Vector3f(6.0f, y + 0.3f, floor_z + 1.8f), 70.0f});
  }
  scene.boxes.push_back({Eigen::Vector3f(-3.5f, -1.5f, floor_z),
                         Eigen::Vector3f(-2.6f, -0.9f, floor_z + 1.0f), 120.0f});  // trolley
  scene.people = {{2.2f, 2.0f}, {-2.5f, 2.6f}, {4.5f, -4.5f}, {-4.6f, -4.8f},
                  {5.0f, 8.2f}, {-8.0f, 5.0f}, {7.0f, -9.5f}, {12.5f, -8.0f}};
  return scene;
}

}  // namespace cleanmap::testing

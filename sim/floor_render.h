// A generated floor RGB-D frame (the simulator, tests and benchmarks): a camera on the robot
// looking down at a gently curved tiled floor (grout lines, speckle fixed to the floor, per-tile
// shade), lit unevenly, with a specular highlight and a soft shadow in the image, spills and crumbs
// on the floor (the dirt ground truth), and boxes standing on it. Depth is the optical-axis
// distance with the structured-light noise model; colour and depth are registered.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "perception/floor/floor_pipeline.h"

namespace cleanmap::sim {

struct FloorBlob {                     // a spill: a union of discs on the floor (map frame)
  std::vector<Eigen::Vector3d> discs;  // x, y, radius
  Eigen::Vector3d rgb{105, 68, 32};
};

struct FloorBox {  // an object standing on the floor, axis-aligned in the map frame
  double x0, y0, x1, y1, height;
};

struct FloorSceneConfig {
  perception::FloorPipelineConfig camera;  // intrinsics and extrinsics used to render
  geometry::Pose2D pose;
  int width = 640, height = 480;
  double sag_m = 0.006;  // the floor rises by this much 1 m from its lowest point (x = 1.5)
  double tile_m = 0.3, grout_m = 0.006;
  std::vector<FloorBlob> spills;
  std::vector<Eigen::Vector3d> crumbs;  // x, y, radius: small dark dots
  std::vector<FloorBox> boxes;
  std::optional<Eigen::Vector3d> highlight;  // image u, v and half-length (px) of a lamp's streak
  bool shadow = true;
  bool depth_noise = true;
  unsigned seed = 1;
};

struct FloorSceneFrame {
  perception::FloorFrame frame;
  perception::MaskImage dirt_truth;    // pixels of visible spills and crumbs
  perception::MaskImage object_truth;  // pixels of boxes
};

// The default camera: 0.55 m above the floor at the robot's front, pitched 50 degrees down.
inline perception::FloorPipelineConfig DefaultFloorCamera() { return {}; }

inline double FloorHeightAt(const FloorSceneConfig& s, double x, double y) {
  (void)y;
  return s.sag_m * (x - 1.5) * (x - 1.5);
}

inline uint32_t Hash2(int64_t a, int64_t b, uint32_t seed) {
  uint64_t h = static_cast<uint64_t>(a) * 0x9E3779B97F4A7C15ull ^
               (static_cast<uint64_t>(b) + 0x632BE59BD9B4E019ull + seed);
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return static_cast<uint32_t>(h);
}

inline FloorSceneFrame RenderFloorScene(const FloorSceneConfig& s) {
  using Eigen::Vector3d;
  FloorSceneFrame out;
  auto& f = out.frame;
  f.color = perception::ColorImage(s.width, s.height);
  f.depth = perception::DepthImage(s.width, s.height);
  f.pose = s.pose;
  out.dirt_truth = perception::MaskImage(s.width, s.height);
  out.object_truth = perception::MaskImage(s.width, s.height);
  const auto& k = s.camera.intrinsics;
  const Eigen::Isometry3d map_from_sensor = geometry::MapFromSensor(s.pose, s.camera.extrinsics);
  const Eigen::Matrix3d map_from_optical = map_from_sensor.linear() * perception::BodyFromOptical();
  const Vector3d origin = map_from_sensor.translation();
  const Vector3d optical_z = map_from_optical.col(2);
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const perception::DepthNoiseModel noise;
  for (int v = 0; v < s.height; ++v) {
    for (int u = 0; u < s.width; ++u) {
      const Vector3d ray =
          (map_from_optical * Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0)).normalized();
      // The curved floor, by fixed-point iteration from the plane z = 0.
      double t = -1;
      if (ray.z() < -1e-6) {
        t = -origin.z() / ray.z();
        for (int i = 0; i < 5; ++i) {
          const Vector3d p = origin + t * ray;
          t = (FloorHeightAt(s, p.x(), p.y()) - origin.z()) / ray.z();
        }
      }
      int hit_box = -1;
      for (size_t b = 0; b < s.boxes.size(); ++b) {
        const FloorBox& box = s.boxes[b];
        const double base = FloorHeightAt(s, 0.5 * (box.x0 + box.x1), 0.5 * (box.y0 + box.y1));
        const Vector3d lo(box.x0, box.y0, base - 0.05), hi(box.x1, box.y1, base + box.height);
        double t0 = 0, t1 = 1e9;
        bool miss = false;
        for (int a = 0; a < 3 && !miss; ++a) {
          if (std::abs(ray[a]) < 1e-12) {
            miss = origin[a] < lo[a] || origin[a] > hi[a];
            continue;
          }
          double near = (lo[a] - origin[a]) / ray[a], far = (hi[a] - origin[a]) / ray[a];
          if (near > far) std::swap(near, far);
          t0 = std::max(t0, near), t1 = std::min(t1, far);
          miss = t0 > t1;
        }
        if (!miss && t0 > 0 && (t < 0 || t0 < t)) t = t0, hit_box = static_cast<int>(b);
      }
      if (t <= 0) continue;
      const Vector3d p = origin + t * ray;
      const double z = (p - origin).dot(optical_z);
      if (z > 4.5) continue;
      const double measured = z + (s.depth_noise ? noise.Sigma(z) * unit(rng) : 0.0);
      f.depth.At(u, v) = static_cast<uint16_t>(std::lround(measured * 1000.0));
      Vector3d rgb;
      if (hit_box >= 0) {
        rgb = Vector3d(55, 85, 160) + 6.0 * Vector3d::Constant(unit(rng));
        out.object_truth.At(u, v) = 255;
      } else {
        const int64_t ti = static_cast<int64_t>(std::floor(p.x() / s.tile_m));
        const int64_t tj = static_cast<int64_t>(std::floor(p.y() / s.tile_m));
        const double fx = p.x() - static_cast<double>(ti) * s.tile_m;
        const double fy = p.y() - static_cast<double>(tj) * s.tile_m;
        const bool grout = fx < s.grout_m || fy < s.grout_m;
        const double shade = static_cast<double>(Hash2(ti, tj, 11) % 17) - 8.0;
        rgb = grout ? Vector3d(128, 122, 115) : Vector3d(205, 195, 175) + Vector3d::Constant(shade);
        // Speckle fixed to the floor, at 3 mm.
        const uint32_t sp = Hash2(static_cast<int64_t>(std::floor(p.x() / 0.003)),
                                  static_cast<int64_t>(std::floor(p.y() / 0.003)), 5);
        rgb += Vector3d::Constant(static_cast<double>(sp % 25) - 12.0);
        bool dirt = false;
        for (const FloorBlob& spill : s.spills) {
          for (const Vector3d& d : spill.discs) {
            if (std::hypot(p.x() - d.x(), p.y() - d.y()) < d.z()) dirt = true;
          }
          if (dirt) {
            rgb = 0.15 * rgb + 0.85 * spill.rgb;
            break;
          }
        }
        for (const Vector3d& c : s.crumbs) {
          if (!dirt && std::hypot(p.x() - c.x(), p.y() - c.y()) < c.z()) {
            dirt = true;
            rgb = Vector3d(70, 45, 25);
          }
        }
        if (dirt) out.dirt_truth.At(u, v) = 255;
      }
      // Lighting in the image: brighter towards the bottom, a soft shadow on the left, and a
      // specular highlight.
      double light = 0.85 + 0.25 * v / s.height;
      if (s.shadow) light *= 1.0 - 0.35 / (1.0 + std::exp((u - 0.22 * s.width) / 12.0));
      rgb *= light;
      if (s.highlight) {
        // A ceiling lamp reflected by the glossy floor: a bright streak with a crisp edge.
        const double du = u - s.highlight->x(), dv = v - s.highlight->y();
        const double a = s.highlight->z(), b = 0.25 * s.highlight->z();
        const double along = 0.94 * du + 0.34 * dv, across = -0.34 * du + 0.94 * dv;
        const double d = std::sqrt(along * along / (a * a) + across * across / (b * b));
        const double g = std::clamp(0.5 + (1.0 - d) * b / 2.0, 0.0, 1.0);
        rgb = (1 - g) * rgb + g * Vector3d(222, 236, 255);  // a cool LED against a warm floor
      }
      for (int c = 0; c < 3; ++c) {
        f.color.At(u, v, c) =
            static_cast<uint8_t>(std::clamp(rgb[c] + 2.0 * unit(rng), 0.0, 255.0));
      }
    }
  }
  return out;
}

// The scene most tests use: a 25 x 15 cm spill and a crumb cluster ahead of the robot, a 2 cm and
// a 6 cm box, a highlight and a shadow. Robot at the origin facing +x: the camera sees x from
// about 0.45 m to 1.45 m ahead, up to 1.3 m from the camera.
inline FloorSceneConfig StandardFloorScene(unsigned seed = 1) {
  FloorSceneConfig s;
  s.camera = DefaultFloorCamera();
  s.seed = seed;
  s.spills.push_back({{{1.10, 0.20, 0.07}, {1.18, 0.25, 0.06}, {1.05, 0.28, 0.05}}, {105, 68, 32}});
  std::mt19937 rng(seed + 100);
  std::uniform_real_distribution<double> jitter(-0.035, 0.035);
  for (int k = 0; k < 14; ++k)
    s.crumbs.emplace_back(0.95 + jitter(rng), -0.30 + jitter(rng), 0.006);
  s.boxes.push_back({1.30, -0.05, 1.42, 0.07, 0.02});  // a 2 cm lid at ~1.3 m
  s.boxes.push_back({0.70, 0.15, 0.82, 0.27, 0.06});   // a 6 cm box
  s.highlight = Eigen::Vector3d(430, 300, 40);
  return s;
}

}  // namespace cleanmap::sim

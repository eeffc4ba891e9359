// A generated floor RGB-D frame (the simulator, tests and benchmarks): a camera on the robot
// looking down at a gently curved floor, lit unevenly, with specular highlights and soft shadows,
// spills and crumbs on the floor (the dirt ground truth), and boxes standing on it. Depth is the
// optical-axis distance with the structured-light noise model; colour and depth are registered.
//
// Floors look like the ones robots clean: tiles with grout of any contrast, two-tone checkerboards,
// marble with veins, wooden planks with seams and grain, each with per-tile shade and speckle fixed
// to the floor. Highlights are lamps reflected by a glossy floor, so they stay put in the image as
// the robot moves; shadows (of people, of shelves) lie on the floor in the map frame.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "perception/floor/floor_pipeline.h"

namespace cleanmap::sim {

struct FloorBlob {                     // a spill: a union of discs on the floor (map frame)
  std::vector<Eigen::Vector3d> discs;  // x, y, radius
  Eigen::Vector3d rgb{105, 68, 32};
  double opacity = 0.85;  // a translucent liquid (juice, water with soap) lets the floor show
  double gloss = 0.0;     // a wet film's sheen: 0..1 of the way towards the lamp's colour
};

struct FloorBox {  // an object standing on the floor, axis-aligned in the map frame
  double x0, y0, x1, y1, height;
};

// A soft shadow on the floor (map frame): an ellipse darkened by `depth` at its centre, fading over
// `soft_m` at its rim: a person standing by (about 0.3 x 0.2 m) or the band a shelf casts.
struct FloorShadow {
  double x = 0, y = 0, rx = 0.3, ry = 0.2, yaw = 0;
  double depth = 0.35, soft_m = 0.04;
};

enum class FloorPatternKind { kTiles, kCheckerboard, kMarble, kPlanks };

struct FloorPattern {
  FloorPatternKind kind = FloorPatternKind::kTiles;
  Eigen::Vector3d base{205, 195, 175};    // tile (or the light squares, or the planks' mean)
  Eigen::Vector3d second{150, 140, 128};  // the dark squares of a checkerboard
  Eigen::Vector3d grout{128, 122, 115};   // grout between tiles, seams between planks
  double tile_m = 0.3, grout_m = 0.006;
  double tile_shade = 8;   // per-tile shade, +- grey levels
  double speckle = 12;     // +- grey levels, fixed to the floor at 3 mm
  double vein_depth = 45;  // marble: how much darker its veins are
  double plank_width_m = 0.18, plank_length_m = 1.2;
  double grain = 14;  // planks: +- grey levels of the wood's grain along the plank
  double mottle = 0;  // +- grey levels of a smooth blotchy field (concrete), 10-40 cm across
};

struct FloorSceneConfig {
  perception::FloorPipelineConfig camera;  // intrinsics and extrinsics used to render
  geometry::Pose2D pose;
  int width = 640, height = 480;
  double sag_m = 0.006;  // the floor rises by this much 1 m from its lowest point (x = 1.5)
  FloorPattern pattern;
  std::vector<FloorBlob> spills;
  std::vector<Eigen::Vector3d> crumbs;  // x, y, radius: small dark dots
  Eigen::Vector3d crumb_rgb{70, 45, 25};
  std::vector<FloorBox> boxes;
  // Image u, v and half-length (px) of each lamp's streak on the glossy floor.
  std::vector<Eigen::Vector3d> highlights;
  std::vector<FloorShadow> shadows;
  bool image_shadow = true;  // a soft shadow over the image's left edge (the robot's own)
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

// Smooth noise in [-1, 1] on a lattice of `cell` metres (value noise, smoothstep between nodes).
inline double ValueNoise(double x, double y, double cell, uint32_t seed) {
  const double gx = x / cell, gy = y / cell;
  const auto ix = static_cast<int64_t>(std::floor(gx)), iy = static_cast<int64_t>(std::floor(gy));
  const double fx = gx - static_cast<double>(ix), fy = gy - static_cast<double>(iy);
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  auto node = [&](int64_t a, int64_t b) { return (Hash2(a, b, seed) % 2001) / 1000.0 - 1.0; };
  const double top = node(ix, iy) + sx * (node(ix + 1, iy) - node(ix, iy));
  const double bottom = node(ix, iy + 1) + sx * (node(ix + 1, iy + 1) - node(ix, iy + 1));
  return top + sy * (bottom - top);
}

inline Eigen::Vector3d TileAlbedo(const FloorPattern& f, double x, double y) {
  const auto ti = static_cast<int64_t>(std::floor(x / f.tile_m));
  const auto tj = static_cast<int64_t>(std::floor(y / f.tile_m));
  const double fx = x - static_cast<double>(ti) * f.tile_m;
  const double fy = y - static_cast<double>(tj) * f.tile_m;
  if (fx < f.grout_m || fy < f.grout_m) return f.grout;
  const bool dark = f.kind == FloorPatternKind::kCheckerboard && ((ti + tj) & 1) != 0;
  const double shade = (static_cast<double>(Hash2(ti, tj, 11) % 1001) / 500.0 - 1.0) * f.tile_shade;
  Eigen::Vector3d rgb = (dark ? f.second : f.base) + Eigen::Vector3d::Constant(shade);
  if (f.kind == FloorPatternKind::kMarble) {
    // Veins: where a warped stripe field crosses zero, darker and slightly cool.
    const double warp = 2.5 * ValueNoise(x, y, 0.25, 31) + 1.2 * ValueNoise(x, y, 0.08, 37);
    const double stripe = std::sin(9.0 * (0.8 * x + 0.6 * y) + 3.0 * warp);
    const double vein = std::exp(-stripe * stripe / 0.004);
    rgb -= f.vein_depth * vein * Eigen::Vector3d(1.0, 0.97, 0.9);
  }
  return rgb;
}

// Planks along x, staggered row by row; seams at their sides and ends; grain along the plank.
inline Eigen::Vector3d PlankAlbedo(const FloorPattern& f, double x, double y) {
  const auto row = static_cast<int64_t>(std::floor(y / f.plank_width_m));
  const double offset = (Hash2(row, 0, 41) % 1000) / 1000.0 * f.plank_length_m;
  const auto col = static_cast<int64_t>(std::floor((x + offset) / f.plank_length_m));
  const double along = x + offset - static_cast<double>(col) * f.plank_length_m;
  const double across = y - static_cast<double>(row) * f.plank_width_m;
  if (along < f.grout_m || across < f.grout_m) return f.grout;
  const double tone =
      (static_cast<double>(Hash2(row, col, 43) % 1001) / 500.0 - 1.0) * f.tile_shade;
  const double grain =
      f.grain * std::sin(140.0 * across +
                         4.0 * ValueNoise(along, across, 0.15, 47u + static_cast<uint32_t>(col)));
  return f.base + Eigen::Vector3d(1.0, 0.8, 0.6) * (tone + grain);
}

inline Eigen::Vector3d FloorAlbedo(const FloorPattern& f, double x, double y) {
  Eigen::Vector3d rgb =
      f.kind == FloorPatternKind::kPlanks ? PlankAlbedo(f, x, y) : TileAlbedo(f, x, y);
  if (f.mottle > 0) {
    rgb += Eigen::Vector3d::Constant(
        f.mottle * (0.7 * ValueNoise(x, y, 0.4, 53) + 0.3 * ValueNoise(x, y, 0.1, 59)));
  }
  const uint32_t sp = Hash2(static_cast<int64_t>(std::floor(x / 0.003)),
                            static_cast<int64_t>(std::floor(y / 0.003)), 5);
  return rgb + Eigen::Vector3d::Constant(static_cast<double>(sp % 1001) / 500.0 - 1.0) * f.speckle;
}

// The floor's colour at a map point with whatever dirt lies there; marks `dirt`.
inline Eigen::Vector3d DirtyFloorColour(const FloorSceneConfig& s, double x, double y, bool* dirt) {
  Eigen::Vector3d rgb = FloorAlbedo(s.pattern, x, y);
  for (const FloorBlob& spill : s.spills) {
    for (const Eigen::Vector3d& d : spill.discs) {
      if (std::hypot(x - d.x(), y - d.y()) >= d.z()) continue;
      *dirt = true;
      rgb = (1 - spill.opacity) * rgb + spill.opacity * spill.rgb;
      rgb = (1 - spill.gloss) * rgb + spill.gloss * Eigen::Vector3d(235, 240, 250);
      return rgb;
    }
  }
  for (const Eigen::Vector3d& c : s.crumbs) {
    if (std::hypot(x - c.x(), y - c.y()) < c.z()) {
      *dirt = true;
      return s.crumb_rgb;
    }
  }
  return rgb;
}

inline double ShadowFactor(const std::vector<FloorShadow>& shadows, double x, double y) {
  double light = 1.0;
  for (const FloorShadow& sh : shadows) {
    const double dx = x - sh.x, dy = y - sh.y;
    // Beyond the rim by many softness lengths the shadow has faded out entirely.
    const double reach = std::max(sh.rx, sh.ry) + 4.0 * sh.soft_m;
    if (dx * dx + dy * dy > reach * reach) continue;
    const double a = std::cos(sh.yaw) * dx + std::sin(sh.yaw) * dy;
    const double b = -std::sin(sh.yaw) * dx + std::cos(sh.yaw) * dy;
    // Distance outside the ellipse's rim, approximately in metres (negative inside).
    const double rim = (std::sqrt(a * a / (sh.rx * sh.rx) + b * b / (sh.ry * sh.ry)) - 1.0) *
                       std::min(sh.rx, sh.ry);
    light *= 1.0 - sh.depth / (1.0 + std::exp(rim / std::max(1e-3, sh.soft_m / 4)));
  }
  return light;
}

// Lighting in the image: brighter towards the bottom, the robot's soft shadow on the left, and
// lamps reflected by the glossy floor (bright streaks with crisp edges, cool LEDs against a warm
// floor).
inline Eigen::Vector3d LitInImage(const FloorSceneConfig& s, int u, int v, Eigen::Vector3d rgb) {
  double light = 0.85 + 0.25 * v / s.height;
  if (s.image_shadow) light *= 1.0 - 0.35 / (1.0 + std::exp((u - 0.22 * s.width) / 12.0));
  rgb *= light;
  for (const Eigen::Vector3d& h : s.highlights) {
    const double du = u - h.x(), dv = v - h.y();
    const double a = h.z(), b = 0.25 * h.z();
    const double along = 0.94 * du + 0.34 * dv, across = -0.34 * du + 0.94 * dv;
    const double d = std::sqrt(along * along / (a * a) + across * across / (b * b));
    const double g = std::clamp(0.5 + (1.0 - d) * b / 2.0, 0.0, 1.0);
    rgb = (1 - g) * rgb + g * Eigen::Vector3d(222, 236, 255);
  }
  return rgb;
}

// Where the ray from `origin` meets the curved floor or a box: the ray parameter (<= 0: nothing
// within reach) and the box hit (-1: the floor).
inline double CastFloorRay(const FloorSceneConfig& s, const Eigen::Vector3d& origin,
                           const Eigen::Vector3d& ray, int* hit_box) {
  double t = -1;
  if (ray.z() < -1e-6) {  // the curved floor, by fixed-point iteration from the plane z = 0
    t = -origin.z() / ray.z();
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector3d p = origin + t * ray;
      t = (FloorHeightAt(s, p.x(), p.y()) - origin.z()) / ray.z();
    }
  }
  *hit_box = -1;
  for (size_t b = 0; b < s.boxes.size(); ++b) {
    const FloorBox& box = s.boxes[b];
    const double base = FloorHeightAt(s, 0.5 * (box.x0 + box.x1), 0.5 * (box.y0 + box.y1));
    const Eigen::Vector3d lo(box.x0, box.y0, base - 0.05), hi(box.x1, box.y1, base + box.height);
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
    if (!miss && t0 > 0 && (t < 0 || t0 < t)) t = t0, *hit_box = static_cast<int>(b);
  }
  return t;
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
      int hit_box = -1;
      const double t = CastFloorRay(s, origin, ray, &hit_box);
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
        bool dirt = false;
        rgb = DirtyFloorColour(s, p.x(), p.y(), &dirt) * ShadowFactor(s.shadows, p.x(), p.y());
        if (dirt) out.dirt_truth.At(u, v) = 255;
      }
      rgb = LitInImage(s, u, v, rgb);
      for (int c = 0; c < 3; ++c) {
        f.color.At(u, v, c) =
            static_cast<uint8_t>(std::clamp(rgb[c] + 2.0 * unit(rng), 0.0, 255.0));
      }
    }
  }
  return out;
}

// The scene most tests use: light tiles with mid-grey grout, a 25 x 15 cm spill and a crumb
// cluster ahead of the robot, a 2 cm and a 6 cm box, a highlight and the robot's shadow. Robot at
// the origin facing +x: the camera sees x from about 0.45 m to 1.45 m ahead, up to 1.3 m from the
// camera.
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
  s.highlights.emplace_back(430, 300, 40);
  return s;
}

// The floors of the generated test set, each as a cleaning robot meets it.
enum class FloorKind {
  kDarkGroutTiles,  // light tiles, 5-7 mm grout 50-80 grey levels darker
  kGlossyTiles,     // light glossy tiles: lamps reflected, a person's and a shelf's shadow
  kPlanks,          // wooden planks, staggered, with seams and grain
  kCheckerboard,    // two-tone tiles
  kMarble,          // marble tiles with veins
};
inline constexpr FloorKind kFloorKinds[] = {FloorKind::kDarkGroutTiles, FloorKind::kGlossyTiles,
                                            FloorKind::kPlanks, FloorKind::kCheckerboard,
                                            FloorKind::kMarble};
inline const char* FloorKindName(FloorKind k) {
  switch (k) {
    case FloorKind::kDarkGroutTiles:
      return "dark-grout tiles";
    case FloorKind::kGlossyTiles:
      return "glossy tiles";
    case FloorKind::kPlanks:
      return "planks";
    case FloorKind::kCheckerboard:
      return "checkerboard";
    case FloorKind::kMarble:
      return "marble";
  }
  return "?";
}

inline FloorPattern PatternOf(FloorKind kind, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  FloorPattern p;
  const double tone = 30 * unit(rng) - 15;
  p.base = Eigen::Vector3d(205, 195, 178) + Eigen::Vector3d::Constant(tone);
  p.tile_m = 0.25 + 0.35 * unit(rng);
  p.grout_m = 0.004 + 0.004 * unit(rng);
  const double grout_contrast =
      kind == FloorKind::kDarkGroutTiles ? 50 + 30 * unit(rng) : 15 + 35 * unit(rng);
  p.grout = p.base - Eigen::Vector3d(1.0, 1.0, 0.92) * grout_contrast;
  switch (kind) {
    case FloorKind::kCheckerboard:
      p.kind = FloorPatternKind::kCheckerboard;
      p.second = p.base - Eigen::Vector3d(1.0, 1.0, 0.95) * (60 + 60 * unit(rng));
      break;
    case FloorKind::kMarble:
      p.kind = FloorPatternKind::kMarble;
      p.base = Eigen::Vector3d(218, 216, 212) + Eigen::Vector3d::Constant(tone / 2);
      p.grout = p.base - Eigen::Vector3d::Constant(20);
      p.vein_depth = 30 + 40 * unit(rng);
      break;
    case FloorKind::kPlanks:
      p.kind = FloorPatternKind::kPlanks;
      p.base = Eigen::Vector3d(176, 128, 84) + Eigen::Vector3d(1.0, 0.8, 0.6) * tone;
      p.grout = p.base * 0.55;
      p.grout_m = 0.003 + 0.002 * unit(rng);
      p.plank_width_m = 0.12 + 0.1 * unit(rng);
      p.tile_shade = 14;
      break;
    default:
      break;
  }
  return p;
}

// The site's floor: a supermarket's light tiles with dark grout, an airport's glossy marble, a
// warehouse's sealed concrete slabs with saw-cut joints. Glossy floors mirror the ceiling lamps.
inline FloorPattern SiteFloorPattern(const std::string& kind, bool* glossy) {
  FloorPattern p;
  *glossy = kind != "warehouse";
  if (kind == "airport") {
    p.kind = FloorPatternKind::kMarble;
    p.base = {214, 212, 206};
    p.grout = {190, 188, 182};
    p.tile_m = 0.6;
    p.grout_m = 0.004;
    p.vein_depth = 45;
  } else if (kind == "warehouse") {
    p.base = {150, 150, 146};
    p.grout = {95, 95, 92};
    p.tile_m = 3.0;
    p.grout_m = 0.005;
    p.tile_shade = 5;
    p.mottle = 14;
  } else {
    p.base = {208, 200, 184};
    p.grout = {140, 134, 124};
    p.tile_m = 0.3;
    p.grout_m = 0.006;
  }
  return p;
}

// A spill of one of the liquids shops and airports see, 5-14 cm across its main disc.
inline FloorBlob RandomSpill(double x, double y, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  struct Liquid {
    Eigen::Vector3d rgb;
    double opacity, gloss;
  };
  static const Liquid kLiquids[] = {
      {{105, 68, 32}, 0.85, 0.05},   // coffee
      {{60, 30, 15}, 0.6, 0.12},     // cola
      {{230, 140, 30}, 0.5, 0.08},   // orange juice: translucent
      {{110, 120, 60}, 0.45, 0.15},  // muddy water: low contrast, glossy
      {{160, 40, 50}, 0.55, 0.1},    // red wine
  };
  const Liquid& l = kLiquids[rng() % std::size(kLiquids)];
  const double r = 0.025 + 0.045 * unit(rng);
  FloorBlob blob{{{x, y, r}}, l.rgb, l.opacity, l.gloss};
  const int lobes = static_cast<int>(rng() % 3);
  for (int k = 0; k < lobes; ++k) {
    const double a = 2 * M_PI * unit(rng), d = r * (0.5 + 0.5 * unit(rng));
    blob.discs.emplace_back(x + d * std::cos(a), y + d * std::sin(a), r * (0.4 + 0.4 * unit(rng)));
  }
  return blob;
}

// One frame of the generated test set: a floor of `kind`, the robot somewhere on it, one or two
// spills, a cluster of crumbs of 1-2 cm, maybe a box, lamps' reflections and shadows as that floor
// has them. Seeds pick everything; tests and benchmarks keep separate seed ranges.
inline FloorSceneConfig GeneratedFloor(FloorKind kind, unsigned seed) {
  std::mt19937 rng(seed * 7919u + static_cast<unsigned>(kind) * 104729u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  FloorSceneConfig s;
  s.camera = DefaultFloorCamera();
  s.seed = seed;
  s.pattern = PatternOf(kind, rng);
  // Near x = 1.5, where the floor's sag is centred, anywhere along y.
  s.pose = {0.5 + 2 * unit(rng), 10 * unit(rng), 2 * M_PI * unit(rng)};
  s.sag_m = 0.004 * unit(rng);
  auto ahead = [&](double x, double y) {  // a point in the camera's view, in the map frame
    const double c = std::cos(s.pose.yaw), n = std::sin(s.pose.yaw);
    return Eigen::Vector2d(s.pose.x + c * x - n * y, s.pose.y + n * x + c * y);
  };
  const int spills = 1 + static_cast<int>(rng() % 2);
  for (int k = 0; k < spills; ++k) {
    const Eigen::Vector2d at = ahead(0.65 + 0.6 * unit(rng), 0.6 * unit(rng) - 0.3);
    s.spills.push_back(RandomSpill(at.x(), at.y(), rng));
  }
  const Eigen::Vector2d crumbs = ahead(0.6 + 0.6 * unit(rng), 0.6 * unit(rng) - 0.3);
  const int n = 5 + static_cast<int>(rng() % 10);
  for (int k = 0; k < n; ++k) {
    s.crumbs.emplace_back(crumbs.x() + 0.1 * unit(rng) - 0.05, crumbs.y() + 0.1 * unit(rng) - 0.05,
                          0.005 + 0.005 * unit(rng));
  }
  s.crumb_rgb = unit(rng) < 0.5 ? Eigen::Vector3d(70, 45, 25) : Eigen::Vector3d(150, 95, 45);
  if (unit(rng) < 0.5) {
    const Eigen::Vector2d at = ahead(0.7 + 0.6 * unit(rng), 0.8 * unit(rng) - 0.4);
    s.boxes.push_back({at.x() - 0.06, at.y() - 0.06, at.x() + 0.06, at.y() + 0.06, 0.04});
  }
  s.image_shadow = unit(rng) < 0.5;
  const bool glossy = kind == FloorKind::kGlossyTiles || kind == FloorKind::kMarble;
  const int lamps = glossy ? 2 + static_cast<int>(rng() % 2) : static_cast<int>(rng() % 2);
  for (int k = 0; k < lamps; ++k) {
    s.highlights.emplace_back(60 + 520 * unit(rng), 60 + 380 * unit(rng), 25 + 30 * unit(rng));
  }
  if (kind == FloorKind::kGlossyTiles || unit(rng) < 0.4) {  // a person's shadow
    const Eigen::Vector2d at = ahead(0.6 + 0.7 * unit(rng), 0.8 * unit(rng) - 0.4);
    s.shadows.push_back({at.x(), at.y(), 0.25, 0.15, unit(rng) * M_PI, 0.25 + 0.2 * unit(rng),
                         0.05 + 0.1 * unit(rng)});
  }
  if (kind == FloorKind::kGlossyTiles || unit(rng) < 0.3) {  // a shelf's shadow: a long band
    const Eigen::Vector2d at = ahead(0.9, unit(rng) < 0.5 ? -0.5 : 0.5);
    s.shadows.push_back(
        {at.x(), at.y(), 2.0, 0.15, s.pose.yaw, 0.2 + 0.2 * unit(rng), 0.08 + 0.1 * unit(rng)});
  }
  return s;
}

}  // namespace cleanmap::sim

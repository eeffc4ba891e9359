#include "perception/floor/floor_pipeline.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <unordered_map>

#include "common/errors.h"

namespace cleanmap::perception {

void ValidateFloorPipelineConfig(const FloorPipelineConfig& c) {
  const auto& k = c.intrinsics;
  if (!(k.fx > 0 && k.fy > 0) || !std::isfinite(k.cx) || !std::isfinite(k.cy)) {
    throw InvalidInput("floor camera intrinsics need fx, fy > 0 and finite cx, cy");
  }
  if (!(c.cell_size_m > 0)) throw InvalidInput("floor cell_size_m must be > 0");
  if (!(c.cell_dirty_fraction > 0 && c.cell_dirty_fraction <= 1)) {
    throw InvalidInput("floor cell_dirty_fraction must be within (0, 1]");
  }
  if (c.projection_stride_px < 1 || c.min_cell_pixels < 1 || c.min_cell_dirt_samples < 0) {
    throw InvalidInput("floor projection stride and min_cell_pixels must be >= 1");
  }
  if (!(c.floor.inlier_sigmas > 0) || c.floor.ransac_iterations < 1 || !(c.floor.max_range_m > 0)) {
    throw InvalidInput("floor model needs inlier_sigmas > 0, iterations >= 1, max_range > 0");
  }
  ValidateDirtDetectorConfig(c.dirt);
}

Eigen::Vector3d MapFromCamera(const FloorPipelineConfig& c, const geometry::Pose2D& pose,
                              const Eigen::Vector3d& camera_point) {
  return geometry::MapFromSensor(pose, c.extrinsics) * (BodyFromOptical() * camera_point);
}

namespace {

void RequireFrame(const FloorFrame& f) {
  if (f.color.empty() || f.depth.empty()) throw InvalidInput("colour and depth images are needed");
  if (f.color.width != f.depth.width || f.color.height != f.depth.height) {
    throw InvalidInput("colour (" + std::to_string(f.color.width) + "x" +
                       std::to_string(f.color.height) + ") and depth (" +
                       std::to_string(f.depth.width) + "x" + std::to_string(f.depth.height) +
                       ") must have the same size: register depth to colour first");
  }
  if (std::all_of(f.depth.data.begin(), f.depth.data.end(), [](uint16_t d) { return d == 0; })) {
    throw InvalidInput("the depth image has no valid pixel (all zero)");
  }
}

// Every stride-th floor pixel through the floor surface into its map cell.
std::vector<PerceivedFloor::CellPixels> ProjectFloorPixels(const FloorFrame& f,
                                                           const FloorPipelineConfig& c,
                                                           const FloorFrameResult& r) {
  Eigen::Isometry3d map_from_optical = geometry::MapFromSensor(f.pose, c.extrinsics);
  map_from_optical.linear() = map_from_optical.linear() * BodyFromOptical();
  std::unordered_map<uint64_t, std::vector<int32_t>> cells;  // key: (i, j) as two 32-bit halves
  cells.reserve(256);
  const int stride = c.projection_stride_px;
  for (int v = stride / 2; v < f.depth.height; v += stride) {
    // Neighbouring pixels of a row mostly fall into one cell: its list is kept at hand.
    uint64_t last_key = 0;
    std::vector<int32_t>* last = nullptr;
    for (int u = stride / 2; u < f.depth.width; u += stride) {
      if (r.segmentation.floor.At(u, v) == 0) continue;
      const auto hit = r.floor.Intersect(c.intrinsics, u, v);
      if (!hit) continue;
      const Eigen::Vector3d p = map_from_optical * *hit;
      const auto i = static_cast<int32_t>(std::floor(p.x() / c.cell_size_m));
      const auto j = static_cast<int32_t>(std::floor(p.y() / c.cell_size_m));
      const uint64_t key =
          (static_cast<uint64_t>(static_cast<uint32_t>(i)) << 32) | static_cast<uint32_t>(j);
      if (!last || key != last_key) last = &cells[key], last_key = key;
      last->push_back(v * f.depth.width + u);
    }
  }
  std::vector<PerceivedFloor::CellPixels> out;
  out.reserve(cells.size());
  for (auto& [key, pixels] : cells) {
    const auto i = static_cast<int32_t>(static_cast<uint32_t>(key >> 32));
    const auto j = static_cast<int32_t>(static_cast<uint32_t>(key));
    out.push_back({(static_cast<double>(i) + 0.5) * c.cell_size_m,
                   (static_cast<double>(j) + 0.5) * c.cell_size_m, std::move(pixels)});
  }
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return std::tie(a.x, a.y) < std::tie(b.x, b.y); });
  return out;
}

// The geometry of a frame (PerceiveFloorFrame without the copy of its colour image).
PerceivedFloor PerceiveGeometry(const FloorFrame& f, const FloorPipelineConfig& c) {
  ValidateFloorPipelineConfig(c);
  RequireFrame(f);
  PerceivedFloor out;
  FloorFrameResult& r = out.result;
  r.floor = FitFloor(f.depth, c.intrinsics, f.ignore, c.floor);
  r.segmentation = SegmentFloor(f.depth, c.intrinsics, r.floor, f.ignore, c.floor.noise, c.objects);
  const Eigen::Isometry3d map_from_sensor = geometry::MapFromSensor(f.pose, c.extrinsics);
  const Eigen::Matrix3d body_from_optical = BodyFromOptical();
  for (const FloorObject& o : r.segmentation.objects) {
    const Eigen::Vector3d p = map_from_sensor * (body_from_optical * o.centroid);
    r.objects.push_back({p.x(), p.y(), o.width_m, o.length_m, o.height_m, o.pixels});
  }
  out.cells = ProjectFloorPixels(f, c, r);
  return out;
}

FloorFrameResult Decide(PerceivedFloor perceived, const ColorImage& color,
                        const FloorPipelineConfig& c, FloorAppearanceModel* memory) {
  FloorFrameResult r = std::move(perceived.result);
  r.dirt = DetectDirt(color, r.segmentation.floor, c.dirt, memory);
  if (!r.dirt.decided) return r;
  for (const auto& cell : perceived.cells) {
    const int n = static_cast<int>(cell.pixels.size());
    if (n < c.min_cell_pixels) continue;
    int dirty = 0;
    double score = 0;
    for (int32_t k : cell.pixels) {
      dirty += r.dirt.mask.data[static_cast<size_t>(k)] != 0;
      const float s = r.dirt.pixel_score.data[static_cast<size_t>(k)];
      score += s > DirtResult::kNoScore ? s : 0.0;
    }
    r.cells.push_back({cell.x, cell.y, score / n,
                       dirty >= c.cell_dirty_fraction * n && dirty >= c.min_cell_dirt_samples, n});
  }
  return r;
}

}  // namespace

PerceivedFloor PerceiveFloorFrame(const FloorFrame& f, const FloorPipelineConfig& c) {
  PerceivedFloor out = PerceiveGeometry(f, c);
  out.color = f.color;
  return out;
}

FloorFrameResult DecideFloorDirt(PerceivedFloor perceived, const FloorPipelineConfig& c,
                                 FloorAppearanceModel* memory) {
  const ColorImage color = std::move(perceived.color);
  return Decide(std::move(perceived), color, c, memory);
}

FloorFrameResult ProcessFloorFrame(const FloorFrame& f, const FloorPipelineConfig& c,
                                   FloorAppearanceModel* memory) {
  // Perceived and decided at once: the frame's colour image is used where it is.
  return Decide(PerceiveGeometry(f, c), f.color, c, memory);
}

}  // namespace cleanmap::perception

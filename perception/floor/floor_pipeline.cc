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

FloorFrameResult ProcessFloorFrame(const FloorFrame& f, const FloorPipelineConfig& c) {
  ValidateFloorPipelineConfig(c);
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
  FloorFrameResult r;
  r.floor = FitFloor(f.depth, c.intrinsics, f.ignore, c.floor);
  r.segmentation = SegmentFloor(f.depth, c.intrinsics, r.floor, f.ignore, c.floor.noise, c.objects);
  r.dirt = DetectDirt(f.color, r.segmentation.floor, c.dirt);

  const Eigen::Isometry3d map_from_sensor = geometry::MapFromSensor(f.pose, c.extrinsics);
  const Eigen::Matrix3d body_from_optical = BodyFromOptical();
  for (const FloorObject& o : r.segmentation.objects) {
    const Eigen::Vector3d p = map_from_sensor * (body_from_optical * o.centroid);
    r.objects.push_back({p.x(), p.y(), o.width_m, o.length_m, o.height_m, o.pixels});
  }
  // Floor pixels through the floor surface into map cells: counts per cell.
  struct Cell {
    int pixels = 0, dirty = 0;
    double score = 0;
  };
  std::unordered_map<uint64_t, Cell> cells;  // key: (i, j) as two 32-bit halves
  cells.reserve(256);
  const int stride = c.projection_stride_px;
  for (int v = stride / 2; v < f.depth.height; v += stride) {
    for (int u = stride / 2; u < f.depth.width; u += stride) {
      if (r.segmentation.floor.At(u, v) == 0) continue;
      const auto hit = r.floor.Intersect(c.intrinsics, u, v);
      if (!hit) continue;
      const Eigen::Vector3d p = map_from_sensor * (body_from_optical * *hit);
      const auto i = static_cast<int32_t>(std::floor(p.x() / c.cell_size_m));
      const auto j = static_cast<int32_t>(std::floor(p.y() / c.cell_size_m));
      Cell& cell =
          cells[(static_cast<uint64_t>(static_cast<uint32_t>(i)) << 32) | static_cast<uint32_t>(j)];
      ++cell.pixels;
      cell.dirty += r.dirt.mask.At(u, v) != 0;
      const float s = r.dirt.pixel_score.At(u, v);
      cell.score += s > DirtResult::kNoScore ? s : 0.0;
    }
  }
  if (r.dirt.decided) {
    for (const auto& [key, cell] : cells) {
      if (cell.pixels < c.min_cell_pixels) continue;
      const auto i = static_cast<int32_t>(static_cast<uint32_t>(key >> 32));
      const auto j = static_cast<int32_t>(static_cast<uint32_t>(key));
      r.cells.push_back({(static_cast<double>(i) + 0.5) * c.cell_size_m,
                         (static_cast<double>(j) + 0.5) * c.cell_size_m, cell.score / cell.pixels,
                         cell.dirty >= c.cell_dirty_fraction * cell.pixels &&
                             cell.dirty >= c.min_cell_dirt_samples,
                         cell.pixels});
    }
  }
  std::sort(r.cells.begin(), r.cells.end(),
            [](const auto& a, const auto& b) { return std::tie(a.x, a.y) < std::tie(b.x, b.y); });
  return r;
}

}  // namespace cleanmap::perception

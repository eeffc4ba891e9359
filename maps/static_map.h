// The site's static map: lidar scans and their sensor origins go into an OctoMap (probabilistic
// 3D occupancy by ray casting), which is projected to a 2D occupied / free / unknown grid at the
// site's cell size: a column is occupied if any voxel between z_min and z_max is, free if it was
// seen and none is, unknown otherwise. The grid uses the map store's cell convention.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cleanmap::maps {

struct StaticMap {
  double cell_size = 0.2;
  int32_t i0 = 0, j0 = 0;  // the grid's first cell (bottom-left)
  int32_t width = 0, height = 0;
  std::vector<int8_t> cells;  // row-major from j0 upwards: -1 unknown, 0 free, 100 occupied
  std::string octree;         // the OctoMap, binary .bt
  int8_t At(int32_t i, int32_t j) const {
    if (i < i0 || j < j0 || i >= i0 + width || j >= j0 + height) return -1;
    return cells[static_cast<size_t>(j - j0) * static_cast<size_t>(width) +
                 static_cast<size_t>(i - i0)];
  }
};

struct StaticMapConfig {
  double resolution_m = 0.1;             // voxel size
  double max_range_m = 12.0;             // rays are cut here (free space only up to it)
  double z_min_m = 0.15, z_max_m = 1.5;  // the band that counts as an obstacle for a scrubber
};

class OccupancyBuilder {
 public:
  explicit OccupancyBuilder(const StaticMapConfig& config);
  ~OccupancyBuilder();
  // Continues from a stored OctoMap (.bt bytes); InvalidInput if they do not parse.
  void Load(const std::string& octree);
  // One scan: points and the sensor origin, in the map frame.
  void AddScan(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& origin);
  StaticMap Project(double cell_size) const;
  size_t scans() const { return scans_; }

 private:
  struct Tree;
  StaticMapConfig config_;
  std::unique_ptr<Tree> tree_;
  size_t scans_ = 0;
};

}  // namespace cleanmap::maps

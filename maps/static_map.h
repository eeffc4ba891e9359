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

inline constexpr size_t kColumnCountBytes = 16;

struct StaticMap {
  double cell_size = 0.2;
  int32_t i0 = 0, j0 = 0;  // the grid's first cell (bottom-left)
  int32_t width = 0, height = 0;
  std::vector<int8_t> cells;  // row-major from j0 upwards: -1 unknown, 0 free, 100 occupied
  std::string octree;         // the OctoMap, binary .bt
  // Per voxel column (StructureGrid), over every scan the map was made of: how many of its voxels
  // in the band were seen occupied, and seen free. kColumnCountBytes per column reached:
  // int32 i, int32 j (voxel indices), uint32 hits, uint32 frees, little-endian.
  std::string column_counts;
  int8_t At(int32_t i, int32_t j) const {
    if (i < i0 || j < j0 || i >= i0 + width || j >= j0 + height) return -1;
    return cells[static_cast<size_t>(j - j0) * static_cast<size_t>(width) +
                 static_cast<size_t>(i - i0)];
  }
};

// Where the site has fixed structure, at voxel resolution: columns of voxels (within the map's
// z band) that are occupied and were seen through rarely. A ray ends on a shelf's face and never
// passes through the shelf, while a spot where someone stood was seen free before they came or
// after they left. A face's own voxels are seen free now and then (range noise, rays at grazing
// angles), so the rule is a share: at most `max_free_share` free observations per occupied one,
// over the scans added (on a simulated supermarket: median 0.6 on shelf and wall faces, 8 where
// people had been), a stored map's included. An occupied column never counted (a map stored
// before the counts were) counts as structure. Components smaller than a given extent are left out:
// someone who stood in one place for all the time the robot looked would otherwise count as
// structure.
class StructureGrid {
 public:
  StructureGrid() = default;
  StructureGrid(double resolution, int64_t i0, int64_t j0, int64_t width, int64_t height,
                std::vector<uint8_t> columns);

  // Whether a structure column's centre lies within `radius` of (x, y), map frame.
  bool Near(double x, double y, double radius) const;
  bool empty() const { return columns_.empty(); }
  size_t columns() const;  // structure columns in all

 private:
  bool At(int64_t i, int64_t j) const;

  double resolution_ = 0.1;
  int64_t i0_ = 0, j0_ = 0, width_ = 0, height_ = 0;  // column i covers [i, i + 1) * resolution
  std::vector<uint8_t> columns_;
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
  // Continues from a stored map: its OctoMap (.bt bytes) and column counts (StaticMap);
  // InvalidInput if they do not parse.
  void Load(const std::string& octree, const std::string& column_counts = {});
  // One scan: points and the sensor origin, in the map frame.
  void AddScan(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& origin);
  StaticMap Project(double cell_size) const;
  // The structure seen so far (see StructureGrid), components at least `min_extent_m` across.
  // `uncounted`: whether an occupied column without counts (a map stored before they were)
  // counts as structure.
  StructureGrid Structure(double min_extent_m, double max_free_share, bool uncounted = true) const;
  size_t scans() const { return scans_; }

 private:
  struct Tree;
  bool InBand(double z, double half) const;  // a voxel at height z, half its size, in the band
  StaticMapConfig config_;
  std::unique_ptr<Tree> tree_;
  size_t scans_ = 0;
};

}  // namespace cleanmap::maps

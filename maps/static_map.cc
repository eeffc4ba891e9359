#include "maps/static_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/errors.h"

namespace cleanmap::maps {

struct OccupancyBuilder::Tree {
  explicit Tree(double resolution) : octree(resolution) {}
  octomap::OcTree octree;
};

OccupancyBuilder::OccupancyBuilder(const StaticMapConfig& config)
    : config_(config), tree_(std::make_unique<Tree>(config.resolution_m)) {
  if (!(config.resolution_m > 0.01) || !(config.max_range_m > 0) ||
      !(config.z_min_m < config.z_max_m)) {
    throw InvalidInput("static map needs a resolution > 1 cm, a range > 0 and z_min < z_max");
  }
}

OccupancyBuilder::~OccupancyBuilder() = default;

void OccupancyBuilder::Load(const std::string& octree) {
  if (octree.empty()) return;
  std::istringstream in(octree);
  if (!tree_->octree.readBinary(in)) throw InvalidInput("the stored OctoMap does not parse");
}

void OccupancyBuilder::AddScan(const std::vector<Eigen::Vector3f>& points,
                               const Eigen::Vector3d& origin) {
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  for (const auto& p : points) cloud.push_back(p.x(), p.y(), p.z());
  tree_->octree.insertPointCloud(
      cloud,
      octomap::point3d(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                       static_cast<float>(origin.z())),
      config_.max_range_m, /*lazy_eval=*/true, /*discretize=*/true);
  ++scans_;
}

StaticMap OccupancyBuilder::Project(double cell_size) const {
  octomap::OcTree& tree = tree_->octree;
  tree.updateInnerOccupancy();
  StaticMap map;
  map.cell_size = cell_size;
  std::ostringstream bt;
  tree.writeBinary(bt);
  map.octree = bt.str();
  if (tree.size() == 0) return map;
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  map.i0 = static_cast<int32_t>(std::floor(x0 / cell_size));
  map.j0 = static_cast<int32_t>(std::floor(y0 / cell_size));
  map.width = static_cast<int32_t>(std::floor(x1 / cell_size)) - map.i0 + 1;
  map.height = static_cast<int32_t>(std::floor(y1 / cell_size)) - map.j0 + 1;
  map.cells.assign(static_cast<size_t>(map.width) * static_cast<size_t>(map.height), -1);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double half = it.getSize() / 2;
    const double z = it.getZ();
    // Voxels that reach above z_min and start below z_max (the floor's voxels do not count).
    if (z + half <= config_.z_min_m || z - half >= config_.z_max_m) continue;
    const bool occupied = tree.isNodeOccupied(*it);
    const int32_t ia = static_cast<int32_t>(std::floor((it.getX() - half) / cell_size));
    const int32_t ib = static_cast<int32_t>(std::floor((it.getX() + half - 1e-6) / cell_size));
    const int32_t ja = static_cast<int32_t>(std::floor((it.getY() - half) / cell_size));
    const int32_t jb = static_cast<int32_t>(std::floor((it.getY() + half - 1e-6) / cell_size));
    for (int32_t j = ja; j <= jb; ++j) {
      for (int32_t i = ia; i <= ib; ++i) {
        if (i < map.i0 || j < map.j0 || i >= map.i0 + map.width || j >= map.j0 + map.height)
          continue;
        int8_t& cell = map.cells[static_cast<size_t>(j - map.j0) * static_cast<size_t>(map.width) +
                                 static_cast<size_t>(i - map.i0)];
        if (occupied) {
          cell = 100;
        } else if (cell < 0) {
          cell = 0;
        }
      }
    }
  }
  return map;
}

}  // namespace cleanmap::maps

#include "perception/rgbd/voxel_clusters.h"

#include <cmath>

namespace cleanmap::perception {
namespace {

// A cube's integer coordinates packed in 21 bits each (+-1M cubes: +-20 km at 2 cm).
uint64_t CubeKey(int64_t i, int64_t j, int64_t k) {
  constexpr int64_t kBias = int64_t{1} << 20;
  constexpr uint64_t kMask = (uint64_t{1} << 21) - 1;
  return (static_cast<uint64_t>(i + kBias) & kMask) << 42 |
         (static_cast<uint64_t>(j + kBias) & kMask) << 21 |
         (static_cast<uint64_t>(k + kBias) & kMask);
}

int64_t Cell(float v, double inverse_size) {
  return static_cast<int64_t>(std::floor(v * inverse_size));
}

}  // namespace

void VoxelGridBuilder::Add(float x, float y, float z, uint8_t r, uint8_t g, uint8_t b) {
  const uint64_t key =
      CubeKey(Cell(x, inverse_leaf_), Cell(y, inverse_leaf_), Cell(z, inverse_leaf_));
  const auto [it, added] = index_.try_emplace(key, static_cast<int>(sums_.size()));
  if (added) sums_.emplace_back();
  Sum& s = sums_[static_cast<size_t>(it->second)];
  s.x += x;
  s.y += y;
  s.z += z;
  s.r += r;
  s.g += g;
  s.b += b;
  ++s.count;
}

std::vector<Voxel> VoxelGridBuilder::Voxels() const {
  std::vector<Voxel> voxels;
  voxels.reserve(sums_.size());
  for (const Sum& s : sums_) {
    const double n = s.count;
    Voxel v;
    v.position = Eigen::Vector3d(s.x / n, s.y / n, s.z / n).cast<float>();
    v.r = static_cast<uint8_t>(std::lround(s.r / n));
    v.g = static_cast<uint8_t>(std::lround(s.g / n));
    v.b = static_cast<uint8_t>(std::lround(s.b / n));
    v.points = s.count;
    voxels.push_back(v);
  }
  return voxels;
}

std::vector<std::vector<int>> EuclideanClusters(const std::vector<Voxel>& voxels, double tolerance,
                                                int min_size, int max_size) {
  // Cells as wide as the tolerance: a neighbour is in the same cell or one of the 26 around it.
  const double inverse = 1.0 / tolerance;
  const auto cell_of = [&](const Voxel& v) {
    return Eigen::Matrix<int64_t, 3, 1>(Cell(v.position.x(), inverse),
                                        Cell(v.position.y(), inverse),
                                        Cell(v.position.z(), inverse));
  };
  std::unordered_map<uint64_t, std::vector<int>> cells;
  cells.reserve(voxels.size());
  for (size_t k = 0; k < voxels.size(); ++k) {
    const auto c = cell_of(voxels[k]);
    cells[CubeKey(c.x(), c.y(), c.z())].push_back(static_cast<int>(k));
  }
  const auto squared = static_cast<float>(tolerance * tolerance);
  std::vector<bool> seen(voxels.size(), false);
  std::vector<std::vector<int>> clusters;
  for (size_t start = 0; start < voxels.size(); ++start) {
    if (seen[start]) continue;
    std::vector<int> cluster{static_cast<int>(start)};
    seen[start] = true;
    for (size_t next = 0; next < cluster.size(); ++next) {
      const Voxel& v = voxels[static_cast<size_t>(cluster[next])];
      const auto c = cell_of(v);
      for (int64_t di = -1; di <= 1; ++di) {
        for (int64_t dj = -1; dj <= 1; ++dj) {
          for (int64_t dk = -1; dk <= 1; ++dk) {
            const auto it = cells.find(CubeKey(c.x() + di, c.y() + dj, c.z() + dk));
            if (it == cells.end()) continue;
            for (const int other : it->second) {
              const auto o = static_cast<size_t>(other);
              if (seen[o] || (voxels[o].position - v.position).squaredNorm() > squared) continue;
              seen[o] = true;
              cluster.push_back(other);
            }
          }
        }
      }
    }
    const auto size = static_cast<int>(cluster.size());
    if (size >= min_size && size <= max_size) clusters.push_back(std::move(cluster));
  }
  return clusters;
}

}  // namespace cleanmap::perception

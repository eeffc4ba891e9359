#include "perception/lidar/ring_clustering.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <tuple>

namespace cleanmap::perception {
namespace {

class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  uint32_t Find(uint32_t a) {
    while (parent_[a] != a) {
      parent_[a] = parent_[parent_[a]];  // path halving
      a = parent_[a];
    }
    return a;
  }
  void Unite(uint32_t a, uint32_t b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<uint32_t> parent_;
};

// 21 bits per axis: +-1M cells, i.e. +-100 km at 0.1 m, far beyond any lidar's range.
constexpr int64_t kBias = 1 << 20;
uint64_t CellKey(int64_t i, int64_t j, int64_t k) {
  return (static_cast<uint64_t>(i + kBias) << 42) | (static_cast<uint64_t>(j + kBias) << 21) |
         static_cast<uint64_t>(k + kBias);
}

}  // namespace

std::vector<ClusterIndices> EuclideanClusters(const LidarCloud& cloud,
                                              const ClusterIndices& indices, float tolerance,
                                              int min_points, int max_points) {
  const size_t n = indices.size();
  if (n == 0) return {};
  // Grid cells of side tolerance / sqrt(3): the diagonal is below the tolerance, so the points
  // of one cell are always connected, and two cells are connected as soon as one pair of their
  // points is. Neighbouring cells reach two cells away in each direction.
  const float side = tolerance / std::sqrt(3.0f) * 0.999f;
  const float inverse = 1.0f / side;
  const float tolerance2 = tolerance * tolerance;
  struct Entry {
    uint64_t key;
    uint32_t local;  // position in `indices`
  };
  std::vector<Entry> entries(n);
  std::vector<int64_t> ci(n), cj(n), ck(n);
  for (size_t a = 0; a < n; ++a) {
    const LidarPoint& p = cloud[static_cast<size_t>(indices[a])];
    ci[a] = static_cast<int64_t>(std::floor(p.x * inverse));
    cj[a] = static_cast<int64_t>(std::floor(p.y * inverse));
    ck[a] = static_cast<int64_t>(std::floor(p.z * inverse));
    entries[a] = {CellKey(ci[a], cj[a], ck[a]), static_cast<uint32_t>(a)};
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& x, const Entry& y) { return x.key < y.key; });
  std::vector<uint64_t> cell_keys;
  std::vector<uint32_t> cell_start;
  for (size_t e = 0; e < n; ++e) {
    if (e == 0 || entries[e].key != entries[e - 1].key) {
      cell_keys.push_back(entries[e].key);
      cell_start.push_back(static_cast<uint32_t>(e));
    }
  }
  cell_start.push_back(static_cast<uint32_t>(n));

  UnionFind sets(n);
  auto close = [&](uint32_t a, uint32_t b) {
    const LidarPoint& p = cloud[static_cast<size_t>(indices[a])];
    const LidarPoint& q = cloud[static_cast<size_t>(indices[b])];
    const float dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
    return dx * dx + dy * dy + dz * dz < tolerance2;  // strict, as FLANN's radius search
  };
  // Each unordered pair of cells within two cells of each other is visited once: the offsets
  // that come after (0, 0, 0) in lexicographic order.
  static const std::vector<std::array<int, 3>> kForward = [] {
    std::vector<std::array<int, 3>> offsets;
    for (int i = -2; i <= 2; ++i) {
      for (int j = -2; j <= 2; ++j) {
        for (int k = -2; k <= 2; ++k) {
          if (std::make_tuple(i, j, k) > std::make_tuple(0, 0, 0)) offsets.push_back({i, j, k});
        }
      }
    }
    return offsets;
  }();
  for (size_t c = 0; c + 1 < cell_start.size(); ++c) {
    const uint32_t begin = cell_start[c], end = cell_start[c + 1];
    const uint32_t first = entries[begin].local;
    for (uint32_t x = begin + 1; x < end; ++x) sets.Unite(first, entries[x].local);
    for (const auto& d : kForward) {
      const uint64_t key = CellKey(ci[first] + d[0], cj[first] + d[1], ck[first] + d[2]);
      const auto it = std::lower_bound(cell_keys.begin(), cell_keys.end(), key);
      if (it == cell_keys.end() || *it != key) continue;
      const size_t other = static_cast<size_t>(it - cell_keys.begin());
      const uint32_t other_first = entries[cell_start[other]].local;
      if (sets.Find(first) == sets.Find(other_first)) continue;
      bool linked = false;
      for (uint32_t x = begin; x < end && !linked; ++x) {
        for (uint32_t y = cell_start[other]; y < cell_start[other + 1] && !linked; ++y) {
          linked = close(entries[x].local, entries[y].local);
        }
      }
      if (linked) sets.Unite(first, other_first);
    }
  }

  // Components in order of their smallest member, members in input order.
  std::vector<int> component(n, -1);
  std::vector<ClusterIndices> clusters;
  for (size_t a = 0; a < n; ++a) {
    const uint32_t root = sets.Find(static_cast<uint32_t>(a));
    if (component[root] < 0) {
      component[root] = static_cast<int>(clusters.size());
      clusters.emplace_back();
    }
    clusters[static_cast<size_t>(component[root])].push_back(indices[a]);
  }
  clusters.erase(std::remove_if(clusters.begin(), clusters.end(),
                                [&](const ClusterIndices& c) {
                                  const int size = static_cast<int>(c.size());
                                  return size < min_points || size > max_points;
                                }),
                 clusters.end());
  return clusters;
}

std::vector<ClusterIndices> ClusterInRings(const LidarCloud& cloud,
                                           const RingClusteringConfig& config) {
  const size_t rings = config.ring_widths.size();
  std::vector<float> outer2(rings);
  float radius = 0.0f;
  for (size_t r = 0; r < rings; ++r) {
    radius += config.ring_widths[r];
    outer2[r] = radius * radius;
  }
  std::vector<ClusterIndices> ring_points(rings);
  for (size_t k = 0; k < cloud.size(); ++k) {
    const LidarPoint& p = cloud[k];
    if (!(p.z >= config.z_min && p.z <= config.z_max)) continue;
    const float d2 = p.x * p.x + p.y * p.y + p.z * p.z;
    if (!(d2 > 0.0f)) continue;  // a ring is (inner, outer]: the origin is in none
    const auto ring = std::lower_bound(outer2.begin(), outer2.end(), d2) - outer2.begin();
    if (static_cast<size_t>(ring) < rings)
      ring_points[static_cast<size_t>(ring)].push_back(static_cast<int>(k));
  }
  std::vector<ClusterIndices> clusters;
  for (size_t r = 0; r < rings; ++r) {
    // As the reference: a ring with no more points than the smallest cluster is skipped.
    if (static_cast<int>(ring_points[r].size()) <= config.min_cluster_points) continue;
    const float tolerance = config.tolerance_step * static_cast<float>(r + 1);
    for (auto& c : EuclideanClusters(cloud, ring_points[r], tolerance, config.min_cluster_points,
                                     config.max_cluster_points)) {
      clusters.push_back(std::move(c));
    }
  }
  return clusters;
}

}  // namespace cleanmap::perception

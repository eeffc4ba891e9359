#include "perception/lidar/ring_clustering.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>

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

namespace {

// The points sorted into grid cells of side tolerance / sqrt(3): the diagonal is below the
// tolerance, so the points of one cell are always connected, and two cells are connected as soon
// as one pair of their points is. Neighbouring cells reach two cells away in each direction.
struct CellBuckets {
  struct Entry {
    uint64_t key;
    uint32_t local;  // position in `indices`
  };
  std::vector<Entry> entries;        // sorted by cell
  std::vector<int64_t> ci, cj, ck;   // each point's cell
  std::vector<uint64_t> cell_keys;   // sorted, one per occupied cell
  std::vector<uint32_t> cell_start;  // its first entry; one past the end last

  std::optional<size_t> Find(uint64_t key) const {
    const auto it = std::lower_bound(cell_keys.begin(), cell_keys.end(), key);
    if (it == cell_keys.end() || *it != key) return std::nullopt;
    return static_cast<size_t>(it - cell_keys.begin());
  }
};

CellBuckets BucketByCell(const LidarCloud& cloud, const ClusterIndices& indices, float tolerance) {
  const size_t n = indices.size();
  const float inverse = 1.0f / (tolerance / std::sqrt(3.0f) * 0.999f);
  CellBuckets b;
  b.entries.resize(n);
  b.ci.resize(n);
  b.cj.resize(n);
  b.ck.resize(n);
  for (size_t a = 0; a < n; ++a) {
    const LidarPoint& p = cloud[static_cast<size_t>(indices[a])];
    b.ci[a] = static_cast<int64_t>(std::floor(p.x * inverse));
    b.cj[a] = static_cast<int64_t>(std::floor(p.y * inverse));
    b.ck[a] = static_cast<int64_t>(std::floor(p.z * inverse));
    b.entries[a] = {CellKey(b.ci[a], b.cj[a], b.ck[a]), static_cast<uint32_t>(a)};
  }
  std::sort(b.entries.begin(), b.entries.end(),
            [](const CellBuckets::Entry& x, const CellBuckets::Entry& y) { return x.key < y.key; });
  for (size_t e = 0; e < n; ++e) {
    if (e == 0 || b.entries[e].key != b.entries[e - 1].key) {
      b.cell_keys.push_back(b.entries[e].key);
      b.cell_start.push_back(static_cast<uint32_t>(e));
    }
  }
  b.cell_start.push_back(static_cast<uint32_t>(n));
  return b;
}

// Each unordered pair of cells within two cells of each other is visited once: a cell's forward
// neighbours are the next two cells of its own (i, j) column (k + 1, k + 2), and the five cells
// k - 2 .. k + 2 of each of the 12 columns (i + di, j + dj) after its own. Keys sort by (i, j, k),
// so each such run of five is one key range, and the range moves forward with the cell: one cursor
// per column sweeps the sorted keys once instead of 124 binary searches per cell.
constexpr std::array<std::array<int, 2>, 12> kForwardColumns = {{{0, 1},
                                                                 {0, 2},
                                                                 {1, -2},
                                                                 {1, -1},
                                                                 {1, 0},
                                                                 {1, 1},
                                                                 {1, 2},
                                                                 {2, -2},
                                                                 {2, -1},
                                                                 {2, 0},
                                                                 {2, 1},
                                                                 {2, 2}}};

// Unites the points of every cell, and every two cells with a pair of points closer than the
// tolerance (strictly, as FLANN's radius search).
void LinkCells(const LidarCloud& cloud, const ClusterIndices& indices, float tolerance,
               const CellBuckets& b, UnionFind& sets) {
  const float tolerance2 = tolerance * tolerance;
  auto link = [&](size_t c, size_t other) {
    const uint32_t first = b.entries[b.cell_start[c]].local;
    const uint32_t other_first = b.entries[b.cell_start[other]].local;
    if (sets.Find(first) == sets.Find(other_first)) return;
    for (uint32_t x = b.cell_start[c]; x < b.cell_start[c + 1]; ++x) {
      const LidarPoint& p = cloud[static_cast<size_t>(indices[b.entries[x].local])];
      for (uint32_t y = b.cell_start[other]; y < b.cell_start[other + 1]; ++y) {
        const LidarPoint& q = cloud[static_cast<size_t>(indices[b.entries[y].local])];
        const float dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
        if (dx * dx + dy * dy + dz * dz < tolerance2) {
          sets.Unite(first, other_first);
          return;
        }
      }
    }
  };
  const size_t cells = b.cell_keys.size();
  std::array<size_t, kForwardColumns.size()> cursor{};
  for (size_t c = 0; c < cells; ++c) {
    const uint32_t begin = b.cell_start[c], end = b.cell_start[c + 1];
    const uint32_t first = b.entries[begin].local;
    for (uint32_t x = begin + 1; x < end; ++x) sets.Unite(first, b.entries[x].local);
    const uint64_t key = b.cell_keys[c];
    for (size_t o = c + 1; o < cells && b.cell_keys[o] <= key + 2; ++o) link(c, o);
    for (size_t q = 0; q < kForwardColumns.size(); ++q) {
      const auto [di, dj] = kForwardColumns[q];
      const uint64_t lo = CellKey(b.ci[first] + di, b.cj[first] + dj, b.ck[first] - 2);
      size_t& at = cursor[q];
      while (at < cells && b.cell_keys[at] < lo) ++at;
      for (size_t o = at; o < cells && b.cell_keys[o] <= lo + 4; ++o) link(c, o);
    }
  }
}

}  // namespace

std::vector<ClusterIndices> EuclideanClusters(const LidarCloud& cloud,
                                              const ClusterIndices& indices, float tolerance,
                                              int min_points, int max_points) {
  const size_t n = indices.size();
  if (n == 0) return {};
  const CellBuckets buckets = BucketByCell(cloud, indices, tolerance);
  UnionFind sets(n);
  LinkCells(cloud, indices, tolerance, buckets, sets);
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

#include "perception/lidar/ring_clustering.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>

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

bool SizeOutside(const ClusterIndices& c, int min_points, int max_points) {
  const int size = static_cast<int>(c.size());
  return size < min_points || size > max_points;
}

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
// The points are copied in cell order, so the pair tests read memory in sequence.
struct CellBuckets {
  std::vector<uint64_t> cell_keys;           // sorted, one per occupied cell
  std::vector<uint32_t> cell_start;          // its first point in `xyz`; one past the end last
  std::vector<std::array<int64_t, 3>> cell;  // its (i, j, k)
  std::vector<std::array<float, 3>> xyz;     // the points, in cell order
  std::vector<uint32_t> cell_of;             // each input point's cell
};

CellBuckets BucketByCell(const LidarCloud& cloud, const ClusterIndices& indices, float tolerance) {
  const size_t n = indices.size();
  const float inverse = 1.0f / (tolerance / std::sqrt(3.0f) * 0.999f);
  std::vector<std::pair<uint64_t, uint32_t>> entries(n);  // (cell key, position in indices)
  std::vector<std::array<int64_t, 3>> point_cell(n);
  for (size_t a = 0; a < n; ++a) {
    const LidarPoint& p = cloud[static_cast<size_t>(indices[a])];
    point_cell[a] = {static_cast<int64_t>(std::floor(p.x * inverse)),
                     static_cast<int64_t>(std::floor(p.y * inverse)),
                     static_cast<int64_t>(std::floor(p.z * inverse))};
    entries[a] = {CellKey(point_cell[a][0], point_cell[a][1], point_cell[a][2]),
                  static_cast<uint32_t>(a)};
  }
  std::sort(entries.begin(), entries.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  CellBuckets b;
  b.xyz.resize(n);
  b.cell_of.resize(n);
  for (size_t e = 0; e < n; ++e) {
    const uint32_t a = entries[e].second;
    if (e == 0 || entries[e].first != entries[e - 1].first) {
      b.cell_keys.push_back(entries[e].first);
      b.cell_start.push_back(static_cast<uint32_t>(e));
      b.cell.push_back(point_cell[a]);
    }
    const LidarPoint& p = cloud[static_cast<size_t>(indices[a])];
    b.xyz[e] = {p.x, p.y, p.z};
    b.cell_of[a] = static_cast<uint32_t>(b.cell_keys.size() - 1);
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

// Unites every two cells with a pair of points closer than the tolerance (strictly, as FLANN's
// radius search). The sets are of cells: a cell's own points are connected by its size.
void LinkCells(float tolerance, const CellBuckets& b, UnionFind& cell_sets) {
  const float tolerance2 = tolerance * tolerance;
  auto link = [&](uint32_t c, uint32_t other) {
    if (cell_sets.Find(c) == cell_sets.Find(other)) return;
    for (uint32_t x = b.cell_start[c]; x < b.cell_start[c + 1]; ++x) {
      const auto& p = b.xyz[x];
      for (uint32_t y = b.cell_start[other]; y < b.cell_start[other + 1]; ++y) {
        const auto& q = b.xyz[y];
        const float dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
        if (dx * dx + dy * dy + dz * dz < tolerance2) {
          cell_sets.Unite(c, other);
          return;
        }
      }
    }
  };
  const uint32_t cells = static_cast<uint32_t>(b.cell_keys.size());
  std::array<uint32_t, kForwardColumns.size()> cursor{};
  for (uint32_t c = 0; c < cells; ++c) {
    const uint64_t key = b.cell_keys[c];
    for (uint32_t o = c + 1; o < cells && b.cell_keys[o] <= key + 2; ++o) link(c, o);
    const auto& [i, j, k] = b.cell[c];
    for (size_t q = 0; q < kForwardColumns.size(); ++q) {
      const uint64_t lo = CellKey(i + kForwardColumns[q][0], j + kForwardColumns[q][1], k - 2);
      uint32_t& at = cursor[q];
      while (at < cells && b.cell_keys[at] < lo) ++at;
      for (uint32_t o = at; o < cells && b.cell_keys[o] <= lo + 4; ++o) link(c, o);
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
  UnionFind cell_sets(buckets.cell_keys.size());
  LinkCells(tolerance, buckets, cell_sets);
  // Components in order of their smallest member, members in input order.
  std::vector<int> component(buckets.cell_keys.size(), -1);
  std::vector<ClusterIndices> clusters;
  for (size_t a = 0; a < n; ++a) {
    const uint32_t root = cell_sets.Find(buckets.cell_of[a]);
    if (component[root] < 0) {
      component[root] = static_cast<int>(clusters.size());
      clusters.emplace_back();
    }
    clusters[static_cast<size_t>(component[root])].push_back(indices[a]);
  }
  std::erase_if(clusters,
                [&](const ClusterIndices& c) { return SizeOutside(c, min_points, max_points); });
  return clusters;
}

namespace {

float SquaredRange(const LidarPoint& p) { return p.x * p.x + p.y * p.y + p.z * p.z; }

// Unites the clusters (ids into `clusters`, by `cluster_of` each point) of ring r and ring r + 1
// that come closer than `tolerance` across their shared boundary at `radius`: only points
// within the tolerance of the boundary can, so only those are clustered again.
void JoinAtBoundary(const LidarCloud& cloud, const std::vector<ClusterIndices>& clusters,
                    const std::vector<int>& cluster_of, std::pair<size_t, size_t> inner,
                    std::pair<size_t, size_t> outer, float radius, float tolerance,
                    UnionFind& sets) {
  const float lo2 = std::max(0.0f, radius - tolerance) * std::max(0.0f, radius - tolerance);
  const float hi2 = (radius + tolerance) * (radius + tolerance);
  ClusterIndices near;
  for (size_t c = inner.first; c < outer.second; ++c) {
    const bool is_inner = c < inner.second;
    for (int k : clusters[c]) {
      const float d2 = SquaredRange(cloud[static_cast<size_t>(k)]);
      if (is_inner ? d2 > lo2 : d2 <= hi2) near.push_back(k);
    }
  }
  if (near.empty()) return;
  for (const ClusterIndices& touching :
       EuclideanClusters(cloud, near, tolerance, 1, std::numeric_limits<int>::max())) {
    for (int k : touching) {
      sets.Unite(static_cast<uint32_t>(cluster_of[static_cast<size_t>(touching.front())]),
                 static_cast<uint32_t>(cluster_of[static_cast<size_t>(k)]));
    }
  }
}

// The clusters of all rings (`ring_range[r]`: ring r's clusters in `clusters`), those touching
// across a boundary merged, in order of their first member.
std::vector<ClusterIndices> JoinAcrossRings(
    const LidarCloud& cloud, std::vector<ClusterIndices> clusters,
    const std::vector<std::pair<size_t, size_t>>& ring_range,
    const std::vector<float>& outer_radius, const RingClusteringConfig& config) {
  std::vector<int> cluster_of(cloud.size(), -1);
  for (size_t c = 0; c < clusters.size(); ++c) {
    for (int k : clusters[c]) cluster_of[static_cast<size_t>(k)] = static_cast<int>(c);
  }
  UnionFind sets(clusters.size());
  for (size_t r = 0; r + 1 < ring_range.size(); ++r) {
    const float tolerance = config.tolerance_step * static_cast<float>(r + 2);
    JoinAtBoundary(cloud, clusters, cluster_of, ring_range[r], ring_range[r + 1], outer_radius[r],
                   tolerance, sets);
  }
  std::vector<ClusterIndices> joined;
  std::vector<int> slot(clusters.size(), -1);
  for (size_t c = 0; c < clusters.size(); ++c) {
    const uint32_t root = sets.Find(static_cast<uint32_t>(c));
    if (slot[root] < 0) {
      slot[root] = static_cast<int>(joined.size());
      joined.emplace_back();
    }
    ClusterIndices& into = joined[static_cast<size_t>(slot[root])];
    into.insert(into.end(), clusters[c].begin(), clusters[c].end());
  }
  std::erase_if(joined, [&](const ClusterIndices& c) {
    return SizeOutside(c, config.min_cluster_points, config.max_cluster_points);
  });
  return joined;
}

}  // namespace

std::vector<ClusterIndices> ClusterInRings(const LidarCloud& cloud, const ClusterIndices& points,
                                           const RingClusteringConfig& config) {
  const size_t rings = config.ring_widths.size();
  std::vector<float> outer_radius(rings), outer2(rings);
  float radius = 0.0f;
  for (size_t r = 0; r < rings; ++r) {
    radius += config.ring_widths[r];
    outer_radius[r] = radius;
    outer2[r] = radius * radius;
  }
  std::vector<ClusterIndices> ring_points(rings);
  for (int k : points) {
    const float d2 = SquaredRange(cloud[static_cast<size_t>(k)]);
    if (!(d2 > 0.0f)) continue;  // a ring is (inner, outer]: the origin is in none
    const auto ring = std::lower_bound(outer2.begin(), outer2.end(), d2) - outer2.begin();
    if (static_cast<size_t>(ring) < rings) ring_points[static_cast<size_t>(ring)].push_back(k);
  }
  // Joining needs every piece, however small; the size limits then apply to the joined clusters.
  const int min_points = config.join_across_rings ? 1 : config.min_cluster_points;
  const int max_points =
      config.join_across_rings ? std::numeric_limits<int>::max() : config.max_cluster_points;
  std::vector<ClusterIndices> clusters;
  std::vector<std::pair<size_t, size_t>> ring_range(rings);
  for (size_t r = 0; r < rings; ++r) {
    ring_range[r].first = clusters.size();
    // As the reference: a ring with no more points than the smallest cluster is skipped.
    if (static_cast<int>(ring_points[r].size()) > config.min_cluster_points) {
      const float tolerance = config.tolerance_step * static_cast<float>(r + 1);
      for (auto& c : EuclideanClusters(cloud, ring_points[r], tolerance, min_points, max_points)) {
        clusters.push_back(std::move(c));
      }
    }
    ring_range[r].second = clusters.size();
  }
  if (!config.join_across_rings) return clusters;
  return JoinAcrossRings(cloud, std::move(clusters), ring_range, outer_radius, config);
}

std::vector<ClusterIndices> ClusterInRings(const LidarCloud& cloud,
                                           const RingClusteringConfig& config) {
  ClusterIndices points;
  points.reserve(cloud.size());
  for (size_t k = 0; k < cloud.size(); ++k) {
    if (cloud[k].z >= config.z_min && cloud[k].z <= config.z_max) {
      points.push_back(static_cast<int>(k));
    }
  }
  return ClusterInRings(cloud, points, config);
}

}  // namespace cleanmap::perception

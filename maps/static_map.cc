#include "maps/static_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <sstream>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/errors.h"

namespace cleanmap::maps {

namespace {

// OctoMap keys are the voxel index offset by half the key range: index i covers
// [i, i + 1) * resolution.
constexpr int64_t kKeyOffset = 32768;

// Per voxel column, over the scans added: voxels in the band seen occupied, and seen free.
struct Counts {
  uint32_t hits = 0, frees = 0;
};

// Counts for every column a ray reached, in dense 128 x 128 tiles made when first reached (and
// 2 MiB of tile pointers per site). A scan updates some 10^5 voxels: one array index per voxel,
// where a hash map of columns took 5 % of a replay's time.
class ColumnCounts {
 public:
  ColumnCounts() : tiles_(size_t{1} << (2 * (16 - kTileBits))) {}

  Counts& At(const octomap::OcTreeKey& key) {
    std::unique_ptr<Tile>& tile = tiles_[TileOf(key)];
    if (!tile) tile = std::make_unique<Tile>();
    return (*tile)[InTile(key)];
  }
  // fn(i, j, counts) for every column a ray reached, i and j its voxel indices.
  template <typename Fn>
  void ForEach(Fn fn) const {
    for (size_t t = 0; t < tiles_.size(); ++t) {
      if (!tiles_[t]) continue;
      const auto ti = static_cast<int64_t>(t >> (16 - kTileBits));
      const auto tj = static_cast<int64_t>(t & ((size_t{1} << (16 - kTileBits)) - 1));
      for (size_t c = 0; c < tiles_[t]->size(); ++c) {
        const Counts& counts = (*tiles_[t])[c];
        if (counts.hits == 0 && counts.frees == 0) continue;
        const int64_t i = (ti << kTileBits | static_cast<int64_t>(c >> kTileBits)) - kKeyOffset;
        const int64_t j = (tj << kTileBits | static_cast<int64_t>(c & kTileMask)) - kKeyOffset;
        fn(i, j, counts);
      }
    }
  }
  // Null for a column no ray reached.
  const Counts* Find(const octomap::OcTreeKey& key) const {
    const std::unique_ptr<Tile>& tile = tiles_[TileOf(key)];
    if (!tile) return nullptr;
    const Counts& counts = (*tile)[InTile(key)];
    return counts.hits == 0 && counts.frees == 0 ? nullptr : &counts;
  }

 private:
  static constexpr int kTileBits = 7;
  static constexpr uint32_t kTileMask = (1u << kTileBits) - 1;
  using Tile = std::array<Counts, size_t{1} << (2 * kTileBits)>;
  static size_t TileOf(const octomap::OcTreeKey& key) {
    return static_cast<size_t>(key[0] >> kTileBits) << (16 - kTileBits) | (key[1] >> kTileBits);
  }
  static size_t InTile(const octomap::OcTreeKey& key) {
    return static_cast<size_t>(key[0] & kTileMask) << kTileBits | (key[1] & kTileMask);
  }
  std::vector<std::unique_ptr<Tile>> tiles_;  // 512 x 512 of them cover OctoMap's key range
};

// Little-endian fixed-size integers in a byte string (the column counts' records).
template <typename T>
void AppendLe(std::string& out, T value) {
  const auto u = static_cast<std::make_unsigned_t<T>>(value);
  for (size_t b = 0; b < sizeof(T); ++b) out.push_back(static_cast<char>((u >> (8 * b)) & 0xff));
}

template <typename T>
T ReadLe(const std::string& in, size_t at) {
  std::make_unsigned_t<T> u = 0;
  for (size_t b = 0; b < sizeof(T); ++b) {
    u |= static_cast<std::make_unsigned_t<T>>(static_cast<unsigned char>(in[at + b])) << (8 * b);
  }
  return static_cast<T>(u);
}

// Calls fn(i, j) for each voxel column a leaf covers (pruned leaves are bigger cubes), i and j
// the columns' voxel indices.
template <typename Fn>
void ForEachColumn(const octomap::OcTree& tree, const octomap::OcTree::leaf_iterator& leaf, Fn fn) {
  const double resolution = tree.getResolution(), half = leaf.getSize() / 2;
  const octomap::OcTreeKey first = tree.coordToKey(leaf.getX() - half + resolution / 2,
                                                   leaf.getY() - half + resolution / 2, 0.0);
  const auto n = static_cast<int64_t>(std::lround(leaf.getSize() / resolution));
  for (int64_t dj = 0; dj < n; ++dj) {
    for (int64_t di = 0; di < n; ++di) fn(first[0] - kKeyOffset + di, first[1] - kKeyOffset + dj);
  }
}

}  // namespace

struct OccupancyBuilder::Tree {
  explicit Tree(double resolution) : octree(resolution) {}
  octomap::OcTree octree;
  ColumnCounts columns;
};

StructureGrid::StructureGrid(double resolution, int64_t i0, int64_t j0, int64_t width,
                             int64_t height, std::vector<uint8_t> columns)
    : resolution_(resolution),
      i0_(i0),
      j0_(j0),
      width_(width),
      height_(height),
      columns_(std::move(columns)) {}

bool StructureGrid::At(int64_t i, int64_t j) const {
  if (i < i0_ || j < j0_ || i >= i0_ + width_ || j >= j0_ + height_) return false;
  return columns_[static_cast<size_t>((j - j0_) * width_ + (i - i0_))] != 0;
}

bool StructureGrid::Near(double x, double y, double radius) const {
  if (columns_.empty()) return false;
  const auto lo = [&](double v) { return static_cast<int64_t>(std::floor(v / resolution_)); };
  for (int64_t j = lo(y - radius); j <= lo(y + radius); ++j) {
    for (int64_t i = lo(x - radius); i <= lo(x + radius); ++i) {
      const double cx = (static_cast<double>(i) + 0.5) * resolution_;
      const double cy = (static_cast<double>(j) + 0.5) * resolution_;
      if (At(i, j) && std::hypot(cx - x, cy - y) <= radius) return true;
    }
  }
  return false;
}

size_t StructureGrid::columns() const {
  return static_cast<size_t>(std::count(columns_.begin(), columns_.end(), uint8_t{1}));
}

OccupancyBuilder::OccupancyBuilder(const StaticMapConfig& config)
    : config_(config), tree_(std::make_unique<Tree>(config.resolution_m)) {
  if (!(config.resolution_m > 0.01) || !(config.max_range_m > 0) ||
      !(config.z_min_m < config.z_max_m)) {
    throw InvalidInput("static map needs a resolution > 1 cm, a range > 0 and z_min < z_max");
  }
}

OccupancyBuilder::~OccupancyBuilder() = default;

void OccupancyBuilder::Load(const std::string& octree, const std::string& column_counts) {
  if (column_counts.size() % kColumnCountBytes != 0) {
    throw InvalidInput("the stored column counts are not whole records");
  }
  if (!octree.empty()) {
    std::istringstream in(octree);
    if (!tree_->octree.readBinary(in)) throw InvalidInput("the stored OctoMap does not parse");
  }
  for (size_t at = 0; at < column_counts.size(); at += kColumnCountBytes) {
    const int32_t i = ReadLe<int32_t>(column_counts, at),
                  j = ReadLe<int32_t>(column_counts, at + 4);
    if (i < -kKeyOffset || i >= kKeyOffset || j < -kKeyOffset || j >= kKeyOffset) {
      throw InvalidInput("the stored column counts name a column outside the map");
    }
    const octomap::OcTreeKey key(static_cast<uint16_t>(i + kKeyOffset),
                                 static_cast<uint16_t>(j + kKeyOffset), 0);
    Counts& counts = tree_->columns.At(key);
    counts.hits += ReadLe<uint32_t>(column_counts, at + 8);
    counts.frees += ReadLe<uint32_t>(column_counts, at + 12);
  }
}

bool OccupancyBuilder::InBand(double z, double half) const {
  // Voxels that reach above z_min and start below z_max (the floor's voxels do not count).
  return z + half > config_.z_min_m && z - half < config_.z_max_m;
}

void OccupancyBuilder::AddScan(const std::vector<Eigen::Vector3f>& points,
                               const Eigen::Vector3d& origin) {
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  for (const auto& p : points) cloud.push_back(p.x(), p.y(), p.z());
  // What OcTree::insertPointCloud does (discretised, lazy), counting per column the voxels seen
  // occupied and seen free (StructureGrid).
  octomap::OcTree& tree = tree_->octree;
  octomap::KeySet free_cells, occupied_cells;
  tree.computeDiscreteUpdate(
      cloud,
      octomap::point3d(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                       static_cast<float>(origin.z())),
      free_cells, occupied_cells, config_.max_range_m);
  const double half = tree.getResolution() / 2;
  for (const octomap::OcTreeKey& key : free_cells) {
    tree.updateNode(key, false, /*lazy_eval=*/true);
    if (InBand(tree.keyToCoord(key[2]), half)) ++tree_->columns.At(key).frees;
  }
  for (const octomap::OcTreeKey& key : occupied_cells) {
    tree.updateNode(key, true, /*lazy_eval=*/true);
    if (InBand(tree.keyToCoord(key[2]), half)) ++tree_->columns.At(key).hits;
  }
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
  tree_->columns.ForEach([&](int64_t i, int64_t j, const Counts& counts) {
    AppendLe(map.column_counts, static_cast<int32_t>(i));
    AppendLe(map.column_counts, static_cast<int32_t>(j));
    AppendLe(map.column_counts, counts.hits);
    AppendLe(map.column_counts, counts.frees);
  });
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
    if (!InBand(it.getZ(), half)) continue;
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

namespace {

// The 8-connected components of `cells` (a width x height grid) at least `min_extent` cells
// across; the others are cleared.
void KeepLargeComponents(std::vector<uint8_t>& cells, int64_t width, int64_t height,
                         int64_t min_extent) {
  std::vector<uint8_t> seen(cells.size(), 0);
  std::vector<int64_t> stack, component;
  for (int64_t start = 0; start < static_cast<int64_t>(cells.size()); ++start) {
    if (!cells[static_cast<size_t>(start)] || seen[static_cast<size_t>(start)]) continue;
    stack = {start};
    component.clear();
    seen[static_cast<size_t>(start)] = 1;
    int64_t i_min = width, i_max = -1, j_min = height, j_max = -1;
    while (!stack.empty()) {
      const int64_t c = stack.back();
      stack.pop_back();
      component.push_back(c);
      const int64_t i = c % width, j = c / width;
      i_min = std::min(i_min, i), i_max = std::max(i_max, i);
      j_min = std::min(j_min, j), j_max = std::max(j_max, j);
      for (int64_t dj = -1; dj <= 1; ++dj) {
        for (int64_t di = -1; di <= 1; ++di) {
          const int64_t ni = i + di, nj = j + dj, n = nj * width + ni;
          if (ni < 0 || nj < 0 || ni >= width || nj >= height) continue;
          if (!cells[static_cast<size_t>(n)] || seen[static_cast<size_t>(n)]) continue;
          seen[static_cast<size_t>(n)] = 1;
          stack.push_back(n);
        }
      }
    }
    if (std::max(i_max - i_min, j_max - j_min) + 1 >= min_extent) continue;
    for (int64_t c : component) cells[static_cast<size_t>(c)] = 0;
  }
}

}  // namespace

StructureGrid OccupancyBuilder::Structure(double min_extent_m, double max_free_share,
                                          bool uncounted) const {
  const octomap::OcTree& tree = tree_->octree;
  const double resolution = tree.getResolution();
  std::vector<std::pair<int64_t, int64_t>> fixed;  // occupied, and seen through rarely
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it) || !InBand(it.getZ(), it.getSize() / 2)) continue;
    ForEachColumn(tree, it, [&](int64_t i, int64_t j) {
      const octomap::OcTreeKey key(static_cast<uint16_t>(i + kKeyOffset),
                                   static_cast<uint16_t>(j + kKeyOffset), 0);
      const Counts* counts = tree_->columns.Find(key);
      if (counts == nullptr ? uncounted : counts->frees <= max_free_share * counts->hits) {
        fixed.emplace_back(i, j);
      }
    });
  }
  if (fixed.empty()) return {};
  int64_t i0 = fixed[0].first, j0 = fixed[0].second, i1 = i0, j1 = j0;
  for (const auto& [i, j] : fixed) {
    i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j), j1 = std::max(j1, j);
  }
  const int64_t width = i1 - i0 + 1, height = j1 - j0 + 1;
  std::vector<uint8_t> columns(static_cast<size_t>(width * height), 0);
  for (const auto& [i, j] : fixed) columns[static_cast<size_t>((j - j0) * width + i - i0)] = 1;
  KeepLargeComponents(columns, width, height,
                      static_cast<int64_t>(std::ceil(min_extent_m / resolution - 1e-9)));
  return StructureGrid(resolution, i0, j0, width, height, std::move(columns));
}

}  // namespace cleanmap::maps

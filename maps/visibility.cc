#include "maps/visibility.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include "maps/static_map.h"

namespace cleanmap::maps {
namespace {

constexpr int8_t kOccupied = 100;
// A per-mission cache: a long mission over a large site stays bounded.
constexpr size_t kMaxCachedCells = 20000;

uint64_t Key(geometry::CellIndex c) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(c.i)) << 32) | static_cast<uint32_t>(c.j);
}

}  // namespace

VisibilityCalculator::VisibilityCalculator(const StaticMap& map, double radius_m)
    : map_(map), radius_cells_(radius_m / map.cell_size) {}

bool VisibilityCalculator::Blocks(geometry::CellIndex cell, geometry::CellIndex from) const {
  // The robot's own cell and its neighbours never block: the map there is the robot itself or
  // noise around it, and the sensors sit above the footprint anyway.
  if (std::abs(cell.i - from.i) <= 1 && std::abs(cell.j - from.j) <= 1) return false;
  return map_.At(cell.i, cell.j) >= kOccupied;
}

bool VisibilityCalculator::LineOfSight(geometry::CellIndex from, geometry::CellIndex to) const {
  // Grid traversal (Amanatides & Woo) between the two cell centres, in cell units. Every cell
  // the segment enters is checked except the target; a segment through a cell corner steps
  // x first, so a diagonal wall with corner-touching cells still blocks.
  const int32_t di = to.i - from.i, dj = to.j - from.j;
  const int step_i = di > 0 ? 1 : (di < 0 ? -1 : 0);
  const int step_j = dj > 0 ? 1 : (dj < 0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  // Parameter t in [0, 1] along the segment; the first boundary is half a cell away.
  const double delta_i = di != 0 ? 1.0 / std::abs(di) : inf;
  const double delta_j = dj != 0 ? 1.0 / std::abs(dj) : inf;
  double next_i = 0.5 * delta_i, next_j = 0.5 * delta_j;
  geometry::CellIndex cell = from;
  const int32_t steps = std::abs(di) + std::abs(dj);
  for (int32_t n = 0; n < steps; ++n) {
    if (next_i <= next_j) {
      cell.i += step_i;
      next_i += delta_i;
    } else {
      cell.j += step_j;
      next_j += delta_j;
    }
    if (cell == to) return true;
    if (Blocks(cell, from)) return false;
  }
  return true;
}

const std::vector<CellRun>& VisibilityCalculator::VisibleRuns(geometry::CellIndex from) {
  const uint64_t key = Key(from);
  if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
  if (cache_.size() >= kMaxCachedCells) cache_.clear();
  std::vector<CellRun>& runs = cache_[key];
  const double r = radius_cells_;
  const auto reach = static_cast<int32_t>(std::floor(r));
  for (int32_t dj = -reach; dj <= reach; ++dj) {
    const double half2 = r * r - double(dj) * dj;
    if (half2 < 0.0) continue;
    const auto half = static_cast<int32_t>(std::floor(std::sqrt(half2)));
    const int32_t j = from.j + dj;
    bool open = false;
    for (int32_t i = from.i - half; i <= from.i + half; ++i) {
      const bool seen = LineOfSight(from, {i, j});
      if (seen && !open) {
        runs.push_back({j, i, i});
        open = true;
      } else if (seen) {
        runs.back().i_end = i;
      } else {
        open = false;
      }
    }
  }
  return runs;
}

}  // namespace cleanmap::maps

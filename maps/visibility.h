// Which cells the robot's sensors can see from where it stands, given the site's static map: a
// cell counts as observed only if the straight line from the robot's cell centre to the cell's
// centre crosses no occupied cell. The cell itself may be occupied (a wall's face is observed);
// unknown cells do not block (nothing says they do). Without this, a cell behind a wall or inside
// a shelf would count as observed just because it is within sensor range, and its presence
// (person-seconds / observed-seconds) would be diluted by time nobody could have seen it.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "geometry/grid_geometry.h"

namespace cleanmap::maps {

struct StaticMap;

// Cells (i_begin..i_end, inclusive) of row j.
struct CellRun {
  int32_t j = 0;
  int32_t i_begin = 0;
  int32_t i_end = 0;
  bool operator==(const CellRun&) const = default;
};

class VisibilityCalculator {
 public:
  // map must outlive the calculator and use the same cell size as the layers it serves.
  VisibilityCalculator(const StaticMap& map, double radius_m);

  // Visible cells whose centre lies within radius of the centre of `from`, as row runs ordered
  // by row, then column. Results are cached per cell: a robot passes the same cells many times.
  const std::vector<CellRun>& VisibleRuns(geometry::CellIndex from);

  bool LineOfSight(geometry::CellIndex from, geometry::CellIndex to) const;

 private:
  bool Blocks(geometry::CellIndex cell, geometry::CellIndex from) const;

  const StaticMap& map_;
  double radius_cells_;
  std::unordered_map<uint64_t, std::vector<CellRun>> cache_;
};

}  // namespace cleanmap::maps

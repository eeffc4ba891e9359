#include "geometry/grid_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cleanmap::geometry {
namespace {

int32_t ClampedFloor(double v) {
  constexpr double kMin = std::numeric_limits<int32_t>::min();
  constexpr double kMax = std::numeric_limits<int32_t>::max();
  const double f = std::floor(v);
  if (!(f >= kMin)) return std::numeric_limits<int32_t>::min();  // also NaN
  if (f > kMax) return std::numeric_limits<int32_t>::max();
  return static_cast<int32_t>(f);
}

}  // namespace

// x / s can land a hair below an exact boundary (0.6 / 0.2 = 2.9999999999999996), so a quotient
// within a relative 1e-9 of an integer is snapped to it: a point written as a boundary in metres
// belongs to the cell above it, as the convention says, and CellOf(CellOrigin(c)) == c.
int32_t GridGeometry::AxisIndex(double v) const {
  const double q = v / cell_size_;
  const double nearest = std::round(q);
  if (std::abs(q - nearest) <= 1e-9 * std::max(1.0, std::abs(q))) return ClampedFloor(nearest);
  return ClampedFloor(q);
}

CellIndex GridGeometry::CellOf(Position p) const { return {AxisIndex(p.x), AxisIndex(p.y)}; }

Position GridGeometry::CellCentre(CellIndex c) const {
  return {(c.i + 0.5) * cell_size_, (c.j + 0.5) * cell_size_};
}

Position GridGeometry::CellOrigin(CellIndex c) const {
  return {c.i * cell_size_, c.j * cell_size_};
}

}  // namespace cleanmap::geometry

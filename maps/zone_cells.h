// Which grid cells a zone covers: those whose centre lies inside the zone's polygon (even-odd
// rule, so a polygon's orientation does not matter).
#pragma once

#include <vector>

#include "geometry/grid_geometry.h"

namespace cleanmap::maps {

bool PolygonContains(const std::vector<geometry::Position>& polygon, geometry::Position p);
double PolygonArea(const std::vector<geometry::Position>& polygon);  // absolute, square metres

// Cells in row-major order (j, then i). Throws InvalidInput past max_cells.
std::vector<geometry::CellIndex> ZoneCells(const std::vector<geometry::Position>& polygon,
                                           const geometry::GridGeometry& geometry,
                                           size_t max_cells = 4'000'000);

}  // namespace cleanmap::maps

// Which grid cells a zone covers: those whose centre lies inside the zone's polygon (even-odd
// rule, so a polygon's orientation does not matter).
#pragma once

#include <vector>

#include "mapstore/grid_geometry.h"

namespace cleanmap::mapstore {

bool PolygonContains(const std::vector<Position>& polygon, Position p);
double PolygonArea(const std::vector<Position>& polygon);  // absolute, square metres

// Cells in row-major order (j, then i). Throws InvalidInput past max_cells.
std::vector<CellIndex> ZoneCells(const std::vector<Position>& polygon, const GridGeometry& geometry,
                                 size_t max_cells = 4'000'000);

}  // namespace cleanmap::mapstore

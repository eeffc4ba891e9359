// Which grid cells a zone covers: those whose centre lies inside the zone's polygon (even-odd
// rule, so a polygon's orientation does not matter).
#pragma once

#include <cstddef>
#include <vector>

#include "geometry/grid_geometry.h"

namespace cleanmap::maps {

bool PolygonContains(const std::vector<geometry::Position>& polygon, geometry::Position p);
double PolygonArea(const std::vector<geometry::Position>& polygon);  // absolute, square metres

// What a zone may be, so that no zone costs planning more than a few hundred milliseconds: at
// most this many vertices, and a bounding box of at most this many cells (160,000 m2 of 0.2 m
// cells, a large airport hall).
inline constexpr size_t kMaxZoneVertices = 1000;
inline constexpr size_t kMaxZoneCells = 4'000'000;

// The cells of the polygon's bounding box (as a double: a box of far vertices overflows int64).
double BoundingBoxCells(const std::vector<geometry::Position>& polygon,
                        const geometry::GridGeometry& geometry);

// Cells in row-major order (j, then i), found a row at a time where the row's centre line
// crosses the polygon's edges (the same crossings PolygonContains counts). Throws InvalidInput
// past max_cells.
std::vector<geometry::CellIndex> ZoneCells(const std::vector<geometry::Position>& polygon,
                                           const geometry::GridGeometry& geometry,
                                           size_t max_cells = kMaxZoneCells);

}  // namespace cleanmap::maps

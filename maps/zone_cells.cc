#include "maps/zone_cells.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace cleanmap::maps {

bool PolygonContains(const std::vector<geometry::Position>& polygon, geometry::Position p) {
  bool inside = false;
  for (size_t a = 0, b = polygon.size() - 1; a < polygon.size(); b = a++) {
    const geometry::Position& pa = polygon[a];
    const geometry::Position& pb = polygon[b];
    if ((pa.y > p.y) != (pb.y > p.y) && p.x < (pb.x - pa.x) * (p.y - pa.y) / (pb.y - pa.y) + pa.x) {
      inside = !inside;
    }
  }
  return inside;
}

double PolygonArea(const std::vector<geometry::Position>& polygon) {
  double twice = 0.0;
  for (size_t a = 0, b = polygon.size() - 1; a < polygon.size(); b = a++) {
    twice += polygon[b].x * polygon[a].y - polygon[a].x * polygon[b].y;
  }
  return std::abs(twice) / 2.0;
}

std::vector<geometry::CellIndex> ZoneCells(const std::vector<geometry::Position>& polygon,
                                           const geometry::GridGeometry& geometry,
                                           size_t max_cells) {
  if (polygon.size() < 3) return {};
  double x0 = polygon[0].x, x1 = x0, y0 = polygon[0].y, y1 = y0;
  for (const geometry::Position& p : polygon) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  const geometry::CellIndex lo = geometry.CellOf({x0, y0}), hi = geometry.CellOf({x1, y1});
  const double box_cells = (double(hi.i) - lo.i + 1) * (double(hi.j) - lo.j + 1);
  if (box_cells > static_cast<double>(max_cells)) {
    throw InvalidInput("zone spans " + std::to_string(static_cast<int64_t>(box_cells)) +
                       " cells, more than the limit of " + std::to_string(max_cells));
  }
  std::vector<geometry::CellIndex> cells;
  for (int32_t j = lo.j; j <= hi.j; ++j) {
    for (int32_t i = lo.i; i <= hi.i; ++i) {
      if (PolygonContains(polygon, geometry.CellCentre({i, j}))) cells.push_back({i, j});
    }
  }
  return cells;
}

}  // namespace cleanmap::maps

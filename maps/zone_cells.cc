#include "maps/zone_cells.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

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

namespace {

struct Box {
  geometry::CellIndex lo, hi;
};

Box CellBox(const std::vector<geometry::Position>& polygon,
            const geometry::GridGeometry& geometry) {
  double x0 = polygon[0].x, x1 = x0, y0 = polygon[0].y, y1 = y0;
  for (const geometry::Position& p : polygon) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  return {geometry.CellOf({x0, y0}), geometry.CellOf({x1, y1})};
}

// Where the line y crosses the polygon's edges, as PolygonContains computes them, sorted.
std::vector<double> Crossings(const std::vector<geometry::Position>& polygon, double y) {
  std::vector<double> xs;
  for (size_t a = 0, b = polygon.size() - 1; a < polygon.size(); b = a++) {
    const geometry::Position& pa = polygon[a];
    const geometry::Position& pb = polygon[b];
    if ((pa.y > y) != (pb.y > y)) xs.push_back((pb.x - pa.x) * (y - pa.y) / (pb.y - pa.y) + pa.x);
  }
  std::sort(xs.begin(), xs.end());
  return xs;
}

}  // namespace

double BoundingBoxCells(const std::vector<geometry::Position>& polygon,
                        const geometry::GridGeometry& geometry) {
  if (polygon.empty()) return 0;
  const Box box = CellBox(polygon, geometry);
  return (double(box.hi.i) - box.lo.i + 1) * (double(box.hi.j) - box.lo.j + 1);
}

std::vector<geometry::CellIndex> ZoneCells(const std::vector<geometry::Position>& polygon,
                                           const geometry::GridGeometry& geometry,
                                           size_t max_cells) {
  if (polygon.size() < 3) return {};
  const double box_cells = BoundingBoxCells(polygon, geometry);
  if (box_cells > static_cast<double>(max_cells)) {
    throw InvalidInput("zone spans " + std::to_string(static_cast<int64_t>(box_cells)) +
                       " cells, more than the limit of " + std::to_string(max_cells));
  }
  const Box box = CellBox(polygon, geometry);
  std::vector<geometry::CellIndex> cells;
  for (int32_t j = box.lo.j; j <= box.hi.j; ++j) {
    const std::vector<double> xs = Crossings(polygon, geometry.CellCentre({box.lo.i, j}).y);
    // A centre is inside when an odd number of crossings lie to its right.
    size_t left = 0;  // crossings at or left of the centre
    for (int32_t i = box.lo.i; i <= box.hi.i; ++i) {
      const double x = geometry.CellCentre({i, j}).x;
      while (left < xs.size() && !(x < xs[left])) ++left;
      if ((xs.size() - left) % 2 == 1) cells.push_back({i, j});
    }
  }
  return cells;
}

}  // namespace cleanmap::maps

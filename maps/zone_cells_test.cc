#include "maps/zone_cells.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/errors.h"

namespace cleanmap::maps {
namespace {

TEST(ZoneCellsTest, CellsWhoseCentreIsInsideTheSquare) {
  const geometry::GridGeometry g(0.2);
  // A 1 x 0.6 m rectangle from (-0.5, 0): cell centres x in {-0.4 .. 0.4}, y in {0.1, 0.3, 0.5}.
  const std::vector<geometry::Position> square = {{-0.5, 0.0}, {0.5, 0.0}, {0.5, 0.6}, {-0.5, 0.6}};
  const auto cells = ZoneCells(square, g);
  EXPECT_EQ(cells.size(), 15u);
  EXPECT_EQ(cells.front(), (geometry::CellIndex{-3, 0}));
  EXPECT_EQ(cells.back(), (geometry::CellIndex{1, 2}));
  EXPECT_DOUBLE_EQ(PolygonArea(square), 0.6);
}

TEST(ZoneCellsTest, OrientationAndConcavityDoNotMatter) {
  const geometry::GridGeometry g(1.0);
  // An L shape, clockwise: 3x3 square minus its top-right 2x2.
  const std::vector<geometry::Position> l_shape = {{0, 0}, {0, 3}, {1, 3}, {1, 1}, {3, 1}, {3, 0}};
  const auto cells = ZoneCells(l_shape, g);
  EXPECT_EQ(cells.size(), 5u);
  EXPECT_FALSE(PolygonContains(l_shape, {2.5, 2.5}));
  EXPECT_TRUE(PolygonContains(l_shape, {0.5, 2.5}));
  EXPECT_DOUBLE_EQ(PolygonArea(l_shape), 5.0);
}

// Rows are filled from the edges' crossings; each cell is exactly what PolygonContains says of
// its centre, for stars that are concave and cross themselves, at vertices on cell centres too.
TEST(ZoneCellsTest, RowsFromCrossingsAreThePointTestCellForCell) {
  const geometry::GridGeometry g(0.2);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int shape = 0; shape < 40; ++shape) {
    std::vector<geometry::Position> polygon;
    const int n = 3 + shape % 17;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * unit(rng), r = 0.5 + 6 * unit(rng);
      // Every fourth shape snaps its vertices to cell centres, where ties would show.
      double x = r * std::cos(a), y = r * std::sin(a);
      if (shape % 4 == 0)
        x = g.CellCentre(g.CellOf({x, y})).x, y = g.CellCentre(g.CellOf({x, y})).y;
      polygon.push_back({x, y});
    }
    if (PolygonArea(polygon) == 0) continue;
    std::vector<geometry::CellIndex> expected;
    const geometry::CellIndex lo = g.CellOf({-7, -7}), hi = g.CellOf({7, 7});
    for (int32_t j = lo.j; j <= hi.j; ++j) {
      for (int32_t i = lo.i; i <= hi.i; ++i) {
        if (PolygonContains(polygon, g.CellCentre({i, j}))) expected.push_back({i, j});
      }
    }
    EXPECT_EQ(ZoneCells(polygon, g), expected) << "shape " << shape;
  }
}

TEST(ZoneCellsTest, RefusesHugeZones) {
  const geometry::GridGeometry g(0.2);
  EXPECT_THROW(ZoneCells({{0, 0}, {1e4, 0}, {1e4, 1e4}}, g), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::maps

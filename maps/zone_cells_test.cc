#include "maps/zone_cells.h"

#include <gtest/gtest.h>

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

TEST(ZoneCellsTest, RefusesHugeZones) {
  const geometry::GridGeometry g(0.2);
  EXPECT_THROW(ZoneCells({{0, 0}, {1e4, 0}, {1e4, 1e4}}, g), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::maps

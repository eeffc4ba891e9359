#include "geometry/grid_geometry.h"

#include <gtest/gtest.h>

namespace cleanmap::geometry {
namespace {

TEST(GridGeometryTest, CellsAreHalfOpenAndFloorNegatives) {
  const GridGeometry g(0.2);
  EXPECT_EQ(g.CellOf({0.0, 0.0}), (CellIndex{0, 0}));
  EXPECT_EQ(g.CellOf({0.199999, 0.0}), (CellIndex{0, 0}));
  EXPECT_EQ(g.CellOf({0.2, 0.4}), (CellIndex{1, 2}));
  EXPECT_EQ(g.CellOf({-0.01, -0.2}), (CellIndex{-1, -1}));
  EXPECT_EQ(g.CellOf({-0.2000001, 0.0}), (CellIndex{-2, 0}));
  EXPECT_EQ(g.CellOf({-3.0, 5.0}), (CellIndex{-15, 25}));
}

TEST(GridGeometryTest, ExactBoundariesBelongToTheUpperCellDespiteRounding) {
  const GridGeometry g(0.2);
  // 0.6 / 0.2 evaluates to 2.9999999999999996 in doubles; the cell must still be 3.
  EXPECT_EQ(g.CellOf({0.6, 0.6}).i, 3);
  for (int i = -500; i <= 500; ++i) {
    const Position origin = g.CellOrigin({i, i});
    EXPECT_EQ(g.CellOf(origin), (CellIndex{i, i})) << "cell " << i;
  }
}

TEST(GridGeometryTest, CentreAndOriginFollowTheConvention) {
  const GridGeometry g(0.2);
  EXPECT_DOUBLE_EQ(g.CellCentre({0, 0}).x, 0.1);
  EXPECT_DOUBLE_EQ(g.CellCentre({-1, 2}).x, -0.1);
  EXPECT_DOUBLE_EQ(g.CellCentre({-1, 2}).y, 0.5);
  EXPECT_DOUBLE_EQ(g.CellOrigin({-1, 2}).y, 0.4);
  EXPECT_EQ(g.CellOf(g.CellCentre({-7, 9})), (CellIndex{-7, 9}));
}

TEST(GridGeometryTest, TilesCoverNegativeCellsWithoutOverlap) {
  EXPECT_EQ(GridGeometry::TileOf({0, 0}), (TileIndex{0, 0}));
  EXPECT_EQ(GridGeometry::TileOf({31, 31}), (TileIndex{0, 0}));
  EXPECT_EQ(GridGeometry::TileOf({32, -1}), (TileIndex{1, -1}));
  EXPECT_EQ(GridGeometry::TileOf({-32, -33}), (TileIndex{-1, -2}));
  // Row-major: +x along a row, rows going up in +y.
  EXPECT_EQ(GridGeometry::OffsetInTile({1, 0}), 1);
  EXPECT_EQ(GridGeometry::OffsetInTile({0, 1}), kTileCells);
  EXPECT_EQ(GridGeometry::OffsetInTile({-1, -1}), kCellsPerTile - 1);
  for (int i = -70; i < 70; i += 3) {
    for (int j = -70; j < 70; j += 5) {
      const CellIndex c{i, j};
      const int offset = GridGeometry::OffsetInTile(c);
      ASSERT_GE(offset, 0);
      ASSERT_LT(offset, kCellsPerTile);
      EXPECT_EQ(GridGeometry::CellAt(GridGeometry::TileOf(c), offset), c);
    }
  }
}

TEST(GridGeometryTest, NonFiniteAndHugeCoordinatesClamp) {
  const GridGeometry g(0.2);
  EXPECT_EQ(g.CellOf({1e300, -1e300}).i, std::numeric_limits<int32_t>::max());
  EXPECT_EQ(g.CellOf({1e300, -1e300}).j, std::numeric_limits<int32_t>::min());
}

}  // namespace
}  // namespace cleanmap::geometry

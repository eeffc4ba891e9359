#include "maps/visibility.h"

#include <gtest/gtest.h>

#include <cmath>

#include "maps/static_map.h"

namespace cleanmap::maps {
namespace {

// A 40 x 40 cell free room (cells -20..19) with a wall along column i = 5 from j = -3 to 3.
StaticMap RoomWithWall() {
  StaticMap map;
  map.cell_size = 0.2;
  map.i0 = -20;
  map.j0 = -20;
  map.width = 40;
  map.height = 40;
  map.cells.assign(40 * 40, 0);
  for (int32_t j = -3; j <= 3; ++j) map.cells[static_cast<size_t>((j + 20) * 40 + (5 + 20))] = 100;
  return map;
}

bool Contains(const std::vector<CellRun>& runs, geometry::CellIndex c) {
  for (const CellRun& r : runs) {
    if (r.j == c.j && c.i >= r.i_begin && c.i <= r.i_end) return true;
  }
  return false;
}

TEST(VisibilityTest, AWallHidesWhatIsBehindItButNotItsFace) {
  const StaticMap map = RoomWithWall();
  VisibilityCalculator vis(map, 2.0);  // 10 cells
  const auto& runs = vis.VisibleRuns({0, 0});
  EXPECT_TRUE(Contains(runs, {4, 0}));   // in front of the wall
  EXPECT_TRUE(Contains(runs, {5, 0}));   // the wall's face
  EXPECT_FALSE(Contains(runs, {6, 0}));  // right behind it
  EXPECT_FALSE(Contains(runs, {9, 1}));
  EXPECT_TRUE(Contains(runs, {-9, 0}));   // the open side
  EXPECT_TRUE(Contains(runs, {6, 8}));    // past the wall's end, seen around it
  EXPECT_FALSE(Contains(runs, {11, 0}));  // beyond the radius
}

TEST(VisibilityTest, WithoutObstaclesTheRunsAreTheDisc) {
  StaticMap map = RoomWithWall();
  std::fill(map.cells.begin(), map.cells.end(), int8_t{0});
  VisibilityCalculator vis(map, 2.0);
  const auto& runs = vis.VisibleRuns({1, -2});
  int cells = 0;
  for (const CellRun& r : runs) cells += r.i_end - r.i_begin + 1;
  int disc = 0;
  for (int di = -10; di <= 10; ++di) {
    for (int dj = -10; dj <= 10; ++dj) disc += di * di + dj * dj <= 100;
  }
  EXPECT_EQ(cells, disc);
  EXPECT_EQ(runs.size(), 21u);  // one run per row
}

TEST(VisibilityTest, UnknownCellsDoNotBlockAndTheRobotsOwnCellNeverDoes) {
  StaticMap map = RoomWithWall();
  std::fill(map.cells.begin(), map.cells.end(), int8_t{-1});
  map.cells[static_cast<size_t>(20 * 40 + 21)] = 100;  // the cell next to the robot at (0, 0)
  VisibilityCalculator vis(map, 2.0);
  EXPECT_TRUE(vis.LineOfSight({0, 0}, {9, 0}));
  // Outside the map's bounds everything is unknown too.
  EXPECT_TRUE(vis.LineOfSight({0, 0}, {-30, 0}));
}

TEST(VisibilityTest, ACornerTouchingDiagonalWallBlocks) {
  StaticMap map = RoomWithWall();
  std::fill(map.cells.begin(), map.cells.end(), int8_t{0});
  // Staircase wall cells (3, -3) (4, -4)... touching by corners only, across the diagonal.
  for (int k = -6; k <= 6; ++k) {
    map.cells[static_cast<size_t>((-k + 20) * 40 + (k + 20))] = 100;
  }
  VisibilityCalculator vis(map, 3.0);
  // This line passes exactly through the corner shared by (0, 0) and (-1, 1), both wall.
  EXPECT_FALSE(vis.LineOfSight({-3, -2}, {2, 3}));
  EXPECT_FALSE(vis.LineOfSight({2, 3}, {-3, -2}));
  std::fill(map.cells.begin(), map.cells.end(), int8_t{0});
  EXPECT_TRUE(vis.LineOfSight({-3, -2}, {2, 3}));
}

}  // namespace
}  // namespace cleanmap::maps

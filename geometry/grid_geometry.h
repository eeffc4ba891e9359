// Map-frame grid geometry: how metres map to cells and cells to tiles.
//
// Frame and index conventions (written down once, tested in grid_geometry_test.cc):
//
//        y (up, north on the site map)
//        ^
//        |   +--------+--------+
//        |   | (0,1)  | (1,1)  |      cell (i, j) covers [i*s, (i+1)*s) x [j*s, (j+1)*s)
//        |   +--------+--------+      with s the site's cell size in metres;
//        |   | (0,0)  | (1,0)  |      i grows with x, j grows with y;
//  ------+---+--------+--------+--> x (right)
//        |(-1,-1)                     negative coordinates floor: x = -0.01 is in cell i = -1.
//
// The grid is unbounded: any int32 index is valid. Cells are stored in square tiles of
// kTileCells x kTileCells; tile (ti, tj) holds cells i in [ti*kTileCells, (ti+1)*kTileCells).
// Inside a tile, cell (i, j) is at row-major offset (j - tj*kTileCells)*kTileCells + (i -
// ti*kTileCells), so rows run along +x and successive rows go up in +y.
#pragma once

#include <cstdint>
#include <functional>

#include "geometry/pose.h"

namespace cleanmap::geometry {

inline constexpr int kTileCells = 32;
inline constexpr int kCellsPerTile = kTileCells * kTileCells;

struct CellIndex {
  int32_t i = 0;
  int32_t j = 0;
  bool operator==(const CellIndex&) const = default;
  auto operator<=>(const CellIndex&) const = default;
};

struct TileIndex {
  int32_t ti = 0;
  int32_t tj = 0;
  bool operator==(const TileIndex&) const = default;
  auto operator<=>(const TileIndex&) const = default;
};

// Integer division rounding towards negative infinity.
constexpr int32_t FloorDiv(int32_t a, int32_t b) {
  const int32_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}

class GridGeometry {
 public:
  // cell_size in metres; must be > 0 (validated by the caller's Config).
  explicit GridGeometry(double cell_size) : cell_size_(cell_size) {}

  double cell_size() const { return cell_size_; }

  // The cell containing a map-frame point (half-open cells, floor for negatives).
  // Coordinates beyond the int32 cell range are clamped to its ends.
  CellIndex CellOf(Position p) const;
  // Centre of a cell in the map frame.
  Position CellCentre(CellIndex c) const;
  // Lower-left corner (minimum x, minimum y) of a cell.
  Position CellOrigin(CellIndex c) const;

  static TileIndex TileOf(CellIndex c) {
    return {FloorDiv(c.i, kTileCells), FloorDiv(c.j, kTileCells)};
  }
  // Row-major offset of a cell inside its tile (see the diagram above).
  static int OffsetInTile(CellIndex c) {
    const TileIndex t = TileOf(c);
    return (c.j - t.tj * kTileCells) * kTileCells + (c.i - t.ti * kTileCells);
  }
  static CellIndex CellAt(TileIndex t, int offset) {
    return {t.ti * kTileCells + offset % kTileCells, t.tj * kTileCells + offset / kTileCells};
  }

 private:
  int32_t AxisIndex(double v) const;
  double cell_size_;
};

}  // namespace cleanmap::geometry

template <>
struct std::hash<cleanmap::geometry::TileIndex> {
  size_t operator()(const cleanmap::geometry::TileIndex& t) const noexcept {
    return std::hash<uint64_t>{}((static_cast<uint64_t>(static_cast<uint32_t>(t.ti)) << 32) |
                                 static_cast<uint32_t>(t.tj));
  }
};

// A sparse, unbounded grid layer of doubles stored as fixed-size tiles (see grid_geometry.h for the
// frame and index conventions). Cells that were never written read as the layer's fill value:
// 0 for accumulators (counts, seconds) and NaN for state layers where "unknown" matters.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "geometry/grid_geometry.h"

namespace cleanmap::maps {

using Tile = std::array<double, geometry::kCellsPerTile>;

class TiledLayer {
 public:
  explicit TiledLayer(double fill = 0.0) : fill_(fill) {}

  double fill() const { return fill_; }
  bool empty() const { return tiles_.empty(); }
  size_t tile_count() const { return tiles_.size(); }

  double Get(geometry::CellIndex c) const;
  // Reference to a cell, creating its tile (filled with fill()) if needed.
  double& At(geometry::CellIndex c);
  Tile& MutableTile(geometry::TileIndex t);
  const Tile* FindTile(geometry::TileIndex t) const;

  const std::unordered_map<geometry::TileIndex, Tile>& tiles() const { return tiles_; }

  // Sum of all stored cells that are not NaN (unwritten cells of a fill-0 layer add nothing).
  double SumKnown() const;

  // this += sign * other, tile by tile (both must use fill 0).
  void Add(const TiledLayer& other, double sign = 1.0);

  // Inclusive cell bounds of all stored tiles; false if the layer is empty.
  bool TileBounds(geometry::CellIndex* min_cell, geometry::CellIndex* max_cell) const;

 private:
  double fill_;
  std::unordered_map<geometry::TileIndex, Tile> tiles_;
};

// Tile BLOB encoding (little-endian, self-describing so old files stay readable):
//   bytes 0-3   magic "CMT1"
//   bytes 4-5   uint16 format version (1)
//   bytes 6-7   uint16 cells per tile side (kTileCells)
//   byte  8     codec: 0 = raw, 1 = zlib deflate of the raw values
//   bytes 9-11  reserved, 0
//   then the payload: kCellsPerTile IEEE-754 float64 values in the row-major order of
//   grid_geometry.h, raw or deflated. Layers are smooth or sparse, so deflate typically shrinks a
//   tile from 8 KiB to a few hundred bytes.
std::string EncodeTile(const Tile& tile);
// Throws StorageError if the blob is not a tile this build can read.
void DecodeTile(std::string_view blob, Tile* tile);

}  // namespace cleanmap::maps

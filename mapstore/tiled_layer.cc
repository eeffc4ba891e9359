#include "mapstore/tiled_layer.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "mapstore/errors.h"

namespace cleanmap::mapstore {
namespace {

constexpr char kMagic[4] = {'C', 'M', 'T', '1'};
constexpr uint16_t kFormatVersion = 1;
constexpr size_t kHeaderBytes = 8;
constexpr size_t kTileBytes = kHeaderBytes + sizeof(double) * kCellsPerTile;

static_assert(std::endian::native == std::endian::little,
              "tile encoding assumes a little-endian host; add byte swapping for others");

}  // namespace

double TiledLayer::Get(CellIndex c) const {
  const auto it = tiles_.find(GridGeometry::TileOf(c));
  if (it == tiles_.end()) return fill_;
  return it->second[GridGeometry::OffsetInTile(c)];
}

double& TiledLayer::At(CellIndex c) {
  return MutableTile(GridGeometry::TileOf(c))[GridGeometry::OffsetInTile(c)];
}

Tile& TiledLayer::MutableTile(TileIndex t) {
  auto [it, inserted] = tiles_.try_emplace(t);
  if (inserted) it->second.fill(fill_);
  return it->second;
}

const Tile* TiledLayer::FindTile(TileIndex t) const {
  const auto it = tiles_.find(t);
  return it == tiles_.end() ? nullptr : &it->second;
}

void TiledLayer::Add(const TiledLayer& other, double sign) {
  for (const auto& [index, src] : other.tiles_) {
    Tile& dst = MutableTile(index);
    for (int k = 0; k < kCellsPerTile; ++k) dst[k] += sign * src[k];
  }
}

bool TiledLayer::TileBounds(CellIndex* min_cell, CellIndex* max_cell) const {
  if (tiles_.empty()) return false;
  TileIndex lo = tiles_.begin()->first, hi = lo;
  for (const auto& [t, tile] : tiles_) {
    lo = {std::min(lo.ti, t.ti), std::min(lo.tj, t.tj)};
    hi = {std::max(hi.ti, t.ti), std::max(hi.tj, t.tj)};
  }
  *min_cell = {lo.ti * kTileCells, lo.tj * kTileCells};
  *max_cell = {(hi.ti + 1) * kTileCells - 1, (hi.tj + 1) * kTileCells - 1};
  return true;
}

std::string EncodeTile(const Tile& tile) {
  std::string blob(kTileBytes, '\0');
  std::memcpy(blob.data(), kMagic, 4);
  const uint16_t version = kFormatVersion, side = kTileCells;
  std::memcpy(blob.data() + 4, &version, 2);
  std::memcpy(blob.data() + 6, &side, 2);
  std::memcpy(blob.data() + kHeaderBytes, tile.data(), sizeof(double) * kCellsPerTile);
  return blob;
}

void DecodeTile(std::string_view blob, Tile* tile) {
  if (blob.size() < kHeaderBytes || std::memcmp(blob.data(), kMagic, 4) != 0) {
    throw StorageError("stored tile has no CMT1 header (corrupt or foreign data)");
  }
  uint16_t version = 0, side = 0;
  std::memcpy(&version, blob.data() + 4, 2);
  std::memcpy(&side, blob.data() + 6, 2);
  if (version != kFormatVersion || side != kTileCells || blob.size() != kTileBytes) {
    throw StorageError("stored tile has format version " + std::to_string(version) + ", side " +
                       std::to_string(side) + ", " + std::to_string(blob.size()) +
                       " bytes; this build reads version 1, side 32");
  }
  std::memcpy(tile->data(), blob.data() + kHeaderBytes, sizeof(double) * kCellsPerTile);
}

}  // namespace cleanmap::mapstore

#include "maps/tiled_layer.h"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "common/errors.h"

namespace cleanmap::maps {
namespace {

constexpr char kMagic[4] = {'C', 'M', 'T', '1'};
constexpr uint16_t kFormatVersion = 1;
constexpr size_t kHeaderBytes = 12;
constexpr size_t kRawBytes = sizeof(double) * geometry::kCellsPerTile;
constexpr uint8_t kCodecRaw = 0;
constexpr uint8_t kCodecDeflate = 1;

static_assert(std::endian::native == std::endian::little,
              "tile encoding assumes a little-endian host; add byte swapping for others");

}  // namespace

double TiledLayer::Get(geometry::CellIndex c) const {
  const auto it = tiles_.find(geometry::GridGeometry::TileOf(c));
  if (it == tiles_.end()) return fill_;
  return it->second[geometry::GridGeometry::OffsetInTile(c)];
}

double& TiledLayer::At(geometry::CellIndex c) {
  return MutableTile(geometry::GridGeometry::TileOf(c))[geometry::GridGeometry::OffsetInTile(c)];
}

Tile& TiledLayer::MutableTile(geometry::TileIndex t) {
  auto [it, inserted] = tiles_.try_emplace(t);
  if (inserted) it->second.fill(fill_);
  return it->second;
}

const Tile* TiledLayer::FindTile(geometry::TileIndex t) const {
  const auto it = tiles_.find(t);
  return it == tiles_.end() ? nullptr : &it->second;
}

double TiledLayer::SumKnown() const {
  double total = 0.0;
  for (const auto& [index, tile] : tiles_) {
    for (double v : tile) {
      if (!std::isnan(v)) total += v;
    }
  }
  return total;
}

void TiledLayer::Add(const TiledLayer& other, double sign) {
  for (const auto& [index, src] : other.tiles_) {
    Tile& dst = MutableTile(index);
    for (int k = 0; k < geometry::kCellsPerTile; ++k) dst[k] += sign * src[k];
  }
}

bool TiledLayer::TileBounds(geometry::CellIndex* min_cell, geometry::CellIndex* max_cell) const {
  if (tiles_.empty()) return false;
  geometry::TileIndex lo = tiles_.begin()->first, hi = lo;
  for (const auto& [t, tile] : tiles_) {
    lo = {std::min(lo.ti, t.ti), std::min(lo.tj, t.tj)};
    hi = {std::max(hi.ti, t.ti), std::max(hi.tj, t.tj)};
  }
  *min_cell = {lo.ti * geometry::kTileCells, lo.tj * geometry::kTileCells};
  *max_cell = {(hi.ti + 1) * geometry::kTileCells - 1, (hi.tj + 1) * geometry::kTileCells - 1};
  return true;
}

std::string EncodeTile(const Tile& tile) {
  uLongf packed_size = compressBound(kRawBytes);
  std::string blob(kHeaderBytes + packed_size, '\0');
  std::memcpy(blob.data(), kMagic, 4);
  const uint16_t version = kFormatVersion, side = geometry::kTileCells;
  std::memcpy(blob.data() + 4, &version, 2);
  std::memcpy(blob.data() + 6, &side, 2);
  // Level 1: nearly all of deflate's gain on these tiles, at a fraction of the time.
  const int rc = compress2(reinterpret_cast<Bytef*>(blob.data() + kHeaderBytes), &packed_size,
                           reinterpret_cast<const Bytef*>(tile.data()), kRawBytes, 1);
  if (rc == Z_OK && packed_size < kRawBytes) {
    blob[8] = static_cast<char>(kCodecDeflate);
    blob.resize(kHeaderBytes + packed_size);
  } else {
    blob[8] = static_cast<char>(kCodecRaw);
    blob.resize(kHeaderBytes + kRawBytes);
    std::memcpy(blob.data() + kHeaderBytes, tile.data(), kRawBytes);
  }
  return blob;
}

void DecodeTile(std::string_view blob, Tile* tile) {
  if (blob.size() < kHeaderBytes || std::memcmp(blob.data(), kMagic, 4) != 0) {
    throw StorageError("stored tile has no CMT1 header (corrupt or foreign data)");
  }
  uint16_t version = 0, side = 0;
  std::memcpy(&version, blob.data() + 4, 2);
  std::memcpy(&side, blob.data() + 6, 2);
  if (version != kFormatVersion || side != geometry::kTileCells) {
    throw StorageError("stored tile has format version " + std::to_string(version) + ", side " +
                       std::to_string(side) + "; this build reads version 1, side 32");
  }
  const auto codec = static_cast<uint8_t>(blob[8]);
  const std::string_view payload = blob.substr(kHeaderBytes);
  if (codec == kCodecRaw && payload.size() == kRawBytes) {
    std::memcpy(tile->data(), payload.data(), kRawBytes);
    return;
  }
  if (codec == kCodecDeflate) {
    uLongf size = kRawBytes;
    const int rc = uncompress(reinterpret_cast<Bytef*>(tile->data()), &size,
                              reinterpret_cast<const Bytef*>(payload.data()), payload.size());
    if (rc == Z_OK && size == kRawBytes) return;
  }
  throw StorageError("stored tile payload is corrupt (codec " + std::to_string(codec) + ", " +
                     std::to_string(payload.size()) + " bytes)");
}

}  // namespace cleanmap::maps

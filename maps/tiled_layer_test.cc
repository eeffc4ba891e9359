#include "maps/tiled_layer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "common/errors.h"

namespace cleanmap::maps {
namespace {

TEST(TiledLayerTest, UnwrittenCellsReadAsFill) {
  TiledLayer counts;
  TiledLayer states(std::nan(""));
  EXPECT_EQ(counts.Get({5, -5}), 0.0);
  EXPECT_TRUE(std::isnan(states.Get({5, -5})));
  states.At({5, -5}) = 1.0;
  EXPECT_EQ(states.Get({5, -5}), 1.0);
  EXPECT_TRUE(std::isnan(states.Get({6, -5})));  // same tile, other cell
  EXPECT_EQ(states.tile_count(), 1u);
}

TEST(TiledLayerTest, SparseAcrossFarApartTiles) {
  TiledLayer layer;
  layer.At({-100000, 3}) += 2;
  layer.At({100000, -3}) += 3;
  EXPECT_EQ(layer.tile_count(), 2u);
  geometry::CellIndex lo, hi;
  ASSERT_TRUE(layer.TileBounds(&lo, &hi));
  EXPECT_LE(lo.i, -100000);
  EXPECT_GE(hi.i, 100000);
  TiledLayer other;
  other.At({-100000, 3}) = 5;
  layer.Add(other, -1.0);
  EXPECT_EQ(layer.Get({-100000, 3}), -3.0);
}

TEST(TiledLayerTest, EncodingRoundTripsAndRejectsForeignBlobs) {
  Tile tile;
  for (int k = 0; k < geometry::kCellsPerTile; ++k) tile[k] = k * 0.5 - 3.0;
  tile[7] = std::nan("");
  const std::string blob = EncodeTile(tile);
  EXPECT_EQ(blob.substr(0, 4), "CMT1");
  Tile decoded;
  DecodeTile(blob, &decoded);
  for (int k = 0; k < geometry::kCellsPerTile; ++k) {
    if (k == 7) {
      EXPECT_TRUE(std::isnan(decoded[k]));
    } else {
      EXPECT_EQ(decoded[k], tile[k]);
    }
  }
  EXPECT_LT(blob.size(), 2000u);  // smooth values deflate well
  Tile noise;
  uint64_t state = 88172645463325252ull;
  for (double& v : noise) {
    state ^= state << 13, state ^= state >> 7, state ^= state << 17;
    std::memcpy(&v, &state, sizeof v);
  }
  const std::string raw = EncodeTile(noise);  // incompressible: stored raw
  EXPECT_EQ(raw[8], 0);
  DecodeTile(raw, &decoded);
  EXPECT_EQ(std::memcmp(decoded.data(), noise.data(), sizeof noise), 0);
  EXPECT_THROW(DecodeTile("nonsense", &decoded), StorageError);
  EXPECT_THROW(DecodeTile(blob.substr(0, blob.size() - 8), &decoded), StorageError);
}

}  // namespace
}  // namespace cleanmap::maps

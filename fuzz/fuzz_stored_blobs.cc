// Bytes read back from the database file (a damaged or hostile file): tile blobs and packed
// record chunks. Decoding must throw StorageError or succeed, never crash.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "common/errors.h"
#include "maps/tiled_layer.h"
#include "mapstore/record_blob.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cleanmap;
  const std::string_view blob(reinterpret_cast<const char*>(data), size);
  try {
    maps::Tile tile;
    maps::DecodeTile(blob, &tile);
  } catch (const StorageError&) {
  }
  try {
    std::vector<maps::Pose> poses;
    mapstore::UnpackRecords(blob, &poses);
  } catch (const StorageError&) {
  }
  try {
    std::vector<maps::DirtObservation> dirt;
    mapstore::UnpackRecords(blob, &dirt);
  } catch (const StorageError&) {
  }
  return 0;
}

// A PCD (Point Cloud Data, PCL's format) reader of our own, for bytes from outside: ascii, binary
// and binary_compressed (LZF) data. PCL's reader trusts the header's counts and sizes and
// corrupts memory on crafted files (found by fuzz/fuzz_clouds.cc); this one checks every size
// against the bytes it has. Reads x, y, z and, if present, intensity of any numeric type and
// colour (PCL's packed 4-byte `rgb` or `rgba` field).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cleanmap::perception {

struct PcdPoint {
  float x = 0, y = 0, z = 0, intensity = 0;
  uint8_t r = 0, g = 0, b = 0;
};

// The points with the header's organisation: an organised cloud (an RGB-D camera's) has
// height > 1 and its points row by row.
struct PcdCloud {
  uint64_t width = 0, height = 1;
  bool has_rgb = false;
  std::vector<PcdPoint> points;
};

// Throw InvalidInput naming `source` and the problem.
std::vector<PcdPoint> ParsePcd(std::string_view bytes, const std::string& source);
PcdCloud ParseOrganisedPcd(std::string_view bytes, const std::string& source);

// LZF decompression (liblzf's format, used by binary_compressed PCD) into exactly `size` bytes;
// throws InvalidInput if the stream is malformed or does not fill them.
std::string LzfDecompress(std::string_view in, size_t size, const std::string& source);

}  // namespace cleanmap::perception

// A PCD (Point Cloud Data, PCL's format) reader of our own, for bytes from outside: ascii, binary
// and binary_compressed (LZF) data. PCL's reader trusts the header's counts and sizes and
// corrupts memory on crafted files (found by fuzz/fuzz_clouds.cc); this one checks every size
// against the bytes it has. Reads x, y, z and, if present, intensity of any numeric type.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace cleanmap::perception {

struct PcdPoint {
  float x = 0, y = 0, z = 0, intensity = 0;
};

// Throws InvalidInput naming `source` and the problem.
std::vector<PcdPoint> ParsePcd(std::string_view bytes, const std::string& source);

// LZF decompression (liblzf's format, used by binary_compressed PCD) into exactly `size` bytes;
// throws InvalidInput if the stream is malformed or does not fill them.
std::string LzfDecompress(std::string_view in, size_t size, const std::string& source);

}  // namespace cleanmap::perception

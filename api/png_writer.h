// A minimal PNG encoder for palette images (colour type 3, 8-bit indices, optional tRNS alpha),
// written on zlib. Heatmaps have at most 256 colours, so one byte per pixel instead of four cuts
// the deflate work (the bulk of rendering) by four; OpenCV's encoder only writes true-colour.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cleanmap::api {

struct PaletteEntry {
  uint8_t r = 0, g = 0, b = 0, a = 255;
};

// indices: width * height bytes, row-major, row 0 at the top. deflate_level 1 (fast) .. 9.
std::string EncodePalettePng(int width, int height, const std::vector<uint8_t>& indices,
                             const std::vector<PaletteEntry>& palette, int deflate_level = 1);

}  // namespace cleanmap::api

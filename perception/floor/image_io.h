// PNG or JPEG bytes to the floor pipeline's images, with clear errors: depth must be 16-bit
// single-channel millimetres, colour 8-bit. The size a header declares is bounded before anything
// is decoded, so an upload cannot make the server allocate more than one large camera frame.
#pragma once

#include <cstdint>
#include <string>

#include "perception/floor/floor_types.h"

namespace cleanmap::perception {

inline constexpr uint32_t kMaxImageSide = 4096;
inline constexpr uint32_t kMaxImagePixels = 4096 * 3072;  // 12.6 Mpx: 36 MiB as RGB

ColorImage DecodeColor(const std::string& bytes, const std::string& what);
DepthImage DecodeDepth(const std::string& bytes, const std::string& what);
MaskImage DecodeMask(const std::string& bytes, const std::string& what);  // non-zero -> 255
std::string EncodePng(const MaskImage& mask);
std::string EncodePng(const ColorImage& color);
std::string EncodePng(const DepthImage& depth);
std::string ReadFileBytes(const std::string& path);  // InvalidInput if unreadable

}  // namespace cleanmap::perception

// PNG (or any format OpenCV reads) bytes to the floor pipeline's images, with clear errors: depth
// must be 16-bit single-channel millimetres, colour 8-bit.
#pragma once

#include <string>

#include "perception/floor/floor_types.h"

namespace cleanmap::perception {

ColorImage DecodeColor(const std::string& bytes, const std::string& what);
DepthImage DecodeDepth(const std::string& bytes, const std::string& what);
MaskImage DecodeMask(const std::string& bytes, const std::string& what);  // non-zero -> 255
std::string EncodePng(const MaskImage& mask);
std::string EncodePng(const ColorImage& color);
std::string EncodePng(const DepthImage& depth);
std::string ReadFileBytes(const std::string& path);  // InvalidInput if unreadable

}  // namespace cleanmap::perception

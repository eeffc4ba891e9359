// Floor-camera uploads: colour, depth and mask images decoded from the bytes of a multipart part
// (perception/floor/image_io.h, OpenCV's decoders underneath). Bad bytes must throw InvalidInput.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/errors.h"
#include "perception/floor/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cleanmap;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    (void)perception::DecodeColor(bytes, "color");
  } catch (const InvalidInput&) {
  }
  try {
    (void)perception::DecodeDepth(bytes, "depth");
  } catch (const InvalidInput&) {
  }
  try {
    (void)perception::DecodeMask(bytes, "mask");
  } catch (const InvalidInput&) {
  }
  return 0;
}

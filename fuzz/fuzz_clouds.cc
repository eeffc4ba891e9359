// Point clouds from outside: KITTI-style .bin float records (ParseBinCloud) and PCD bytes
// (ParsePcdCloud, our own parser), as a mission log or an upload hands them over. Bad bytes must
// throw InvalidInput, never crash.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "common/errors.h"
#include "perception/lidar/cloud_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cleanmap;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    (void)perception::ParseBinCloud(bytes, "fuzz.bin");
  } catch (const InvalidInput&) {
  }
  try {
    (void)perception::ParsePcdCloud(bytes, "fuzz.pcd");
  } catch (const InvalidInput&) {
  }
  return 0;
}

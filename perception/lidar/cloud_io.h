// Reading lidar clouds: PCD files in all three encodings (ascii, binary, binary_compressed) by
// our own checked parser (pcd_parser.h), KITTI-style `.bin` files (little-endian float32 x, y, z,
// intensity), and the same `.bin` layout from memory (an HTTP body). Returns only finite points;
// zero returns (a point exactly at the sensor origin, how some drivers mark "no echo") are dropped
// too. Throws InvalidInput with the reason for an unreadable file.
#pragma once

#include <string>
#include <string_view>

#include "perception/lidar/lidar_types.h"

namespace cleanmap::perception {

struct CloudReadStats {
  size_t points_in_file = 0;
  size_t dropped_non_finite = 0;
  size_t dropped_zero = 0;
};

LidarCloud ReadCloudFile(const std::string& path, CloudReadStats* stats = nullptr);
LidarCloud ReadPcdFile(const std::string& path, CloudReadStats* stats = nullptr);
LidarCloud ReadBinFile(const std::string& path, CloudReadStats* stats = nullptr);
LidarCloud ParsePcdCloud(std::string_view bytes, const std::string& source,
                         CloudReadStats* stats = nullptr);
LidarCloud ParseBinCloud(std::string_view bytes, const std::string& source,
                         CloudReadStats* stats = nullptr);

}  // namespace cleanmap::perception

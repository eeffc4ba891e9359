#include "perception/lidar/cloud_io.h"

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

bool Keep(const LidarPoint& p, CloudReadStats* stats) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
      !std::isfinite(p.intensity)) {
    ++stats->dropped_non_finite;
    return false;
  }
  if (p.x == 0.0f && p.y == 0.0f && p.z == 0.0f) {
    ++stats->dropped_zero;
    return false;
  }
  return true;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

LidarCloud ReadPcdFile(const std::string& path, CloudReadStats* stats) {
  CloudReadStats local;
  if (stats == nullptr) stats = &local;
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  // The header first: PCL 1.13's read() dereferences a bad header and crashes on junk files.
  {
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0, data_type = 0;
    unsigned int data_index = 0;
    if (reader.readHeader(path, blob, origin, orientation, version, data_type, data_index) != 0 ||
        blob.fields.empty()) {
      throw InvalidInput(path + ": not a PCD file (no valid header)");
    }
    if (blob.width * blob.height == 0) return {};
  }
  // PCL prints its own complaints to stderr; the exception below says what matters.
  if (reader.read(path, blob) != 0) {
    throw InvalidInput(path + ": not a readable PCD file (missing, truncated or malformed)");
  }
  bool has_x = false, has_intensity = false;
  for (const auto& field : blob.fields) {
    has_x = has_x || field.name == "x";
    has_intensity = has_intensity || field.name == "intensity";
  }
  if (!has_x) throw InvalidInput(path + ": the PCD file has no x/y/z fields");
  pcl::PointCloud<pcl::PointXYZI> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);  // a missing intensity field reads as 0
  stats->points_in_file = cloud.size();
  LidarCloud out;
  out.reserve(cloud.size());
  for (const auto& p : cloud.points) {
    const LidarPoint q{p.x, p.y, p.z, has_intensity ? p.intensity : 0.0f};
    if (Keep(q, stats)) out.push_back(q);
  }
  return out;
}

LidarCloud ParseBinCloud(std::string_view bytes, const std::string& source, CloudReadStats* stats) {
  CloudReadStats local;
  if (stats == nullptr) stats = &local;
  constexpr size_t kRecord = 4 * sizeof(float);
  if (bytes.size() % kRecord != 0) {
    throw InvalidInput(source + ": " + std::to_string(bytes.size()) +
                       " bytes is not a whole number of float32 (x, y, z, intensity) records");
  }
  stats->points_in_file = bytes.size() / kRecord;
  LidarCloud out;
  out.reserve(stats->points_in_file);
  for (size_t offset = 0; offset < bytes.size(); offset += kRecord) {
    float v[4];
    std::memcpy(v, bytes.data() + offset, kRecord);
    const LidarPoint p{v[0], v[1], v[2], v[3]};
    if (Keep(p, stats)) out.push_back(p);
  }
  return out;
}

LidarCloud ReadBinFile(const std::string& path, CloudReadStats* stats) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot open file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) throw InvalidInput(path + ": empty file (no points)");
  return ParseBinCloud(bytes, path, stats);
}

LidarCloud ReadCloudFile(const std::string& path, CloudReadStats* stats) {
  if (EndsWith(path, ".pcd")) return ReadPcdFile(path, stats);
  if (EndsWith(path, ".bin")) return ReadBinFile(path, stats);
  throw InvalidInput(path + ": unknown cloud format (expected .pcd or .bin)");
}

}  // namespace cleanmap::perception

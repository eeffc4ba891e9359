#include "perception/lidar/cloud_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "common/errors.h"
#include "common/input_files.h"
#include "perception/lidar/pcd_parser.h"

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

LidarCloud ParsePcdCloud(std::string_view bytes, const std::string& source, CloudReadStats* stats) {
  CloudReadStats local;
  if (stats == nullptr) stats = &local;
  const std::vector<PcdPoint> points = ParsePcd(bytes, source);
  stats->points_in_file = points.size();
  LidarCloud out;
  out.reserve(points.size());
  for (const PcdPoint& p : points) {
    const LidarPoint q{p.x, p.y, p.z, p.intensity};  // a missing intensity field reads as 0
    if (Keep(q, stats)) out.push_back(q);
  }
  return out;
}

namespace {

// The whole file in one read: a character-by-character istreambuf_iterator copy cost more than
// parsing the cloud (5 % of a replay in perf).
std::string ReadWholeFile(const std::string& path) {
  const uintmax_t size = RequireInputFile(path, kMaxFrameFileBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot open the file");
  std::string bytes(static_cast<size_t>(size), '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) {
    throw InvalidInput(path + ": cannot read the file");
  }
  return bytes;
}

}  // namespace

LidarCloud ReadPcdFile(const std::string& path, CloudReadStats* stats) {
  return ParsePcdCloud(ReadWholeFile(path), path, stats);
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
  const std::string bytes = ReadWholeFile(path);
  if (bytes.empty()) throw InvalidInput(path + ": empty file (no points)");
  return ParseBinCloud(bytes, path, stats);
}

LidarCloud ReadCloudFile(const std::string& path, CloudReadStats* stats) {
  if (EndsWith(path, ".pcd")) return ReadPcdFile(path, stats);
  if (EndsWith(path, ".bin")) return ReadBinFile(path, stats);
  throw InvalidInput(path + ": unknown cloud format (expected .pcd or .bin)");
}

}  // namespace cleanmap::perception

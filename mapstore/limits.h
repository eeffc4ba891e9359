// Bounds on what the map store accepts, so that no input can ask for unbounded work or memory
// (a track point a thousand kilometres away, a mission spanning centuries).
#pragma once

#include <cmath>
#include <string_view>

namespace cleanmap::mapstore {

inline constexpr double kMaxCoordinate = 100'000.0;       // metres from the map origin
inline constexpr double kMinInstant = 0.0;                // 1970-01-01
inline constexpr double kMaxInstant = 253'402'300'800.0;  // 10000-01-01
inline constexpr double kMaxMissionSeconds = 48 * 3600.0;
inline constexpr int kMaxDirtSamples = 1 << 24;  // pixels one frame judged in one cell
inline constexpr int kMaxFloorImageDays = 3650;  // how long a site may keep its floor images
// One kept floor image's PNGs together (the upload limit bounds them first; this bounds imports).
inline constexpr size_t kMaxFloorImageBytes = 64u << 20;

inline bool ValidCoordinate(double v) { return std::isfinite(v) && std::abs(v) <= kMaxCoordinate; }
inline bool ValidInstant(double t) { return t >= kMinInstant && t < kMaxInstant; }

// A name people give things (a site, a zone, a token, a robot): 1..max bytes without control
// characters, so that it cannot forge lines in a listing, and without the characters in
// `forbidden` (a path separator where the name is a path segment, a comma where it is a CSV field).
inline bool ValidName(std::string_view name, size_t max, std::string_view forbidden = "") {
  if (name.empty() || name.size() > max) return false;
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f || forbidden.find(c) != std::string_view::npos) return false;
  }
  return true;
}

}  // namespace cleanmap::mapstore

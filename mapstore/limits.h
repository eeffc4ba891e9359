// Bounds on what the map store accepts, so that no input can ask for unbounded work or memory
// (a track point a thousand kilometres away, a mission spanning centuries).
#pragma once

#include <cmath>

namespace cleanmap::mapstore {

inline constexpr double kMaxCoordinate = 100'000.0;       // metres from the map origin
inline constexpr double kMinInstant = 0.0;                // 1970-01-01
inline constexpr double kMaxInstant = 253'402'300'800.0;  // 10000-01-01
inline constexpr double kMaxMissionSeconds = 48 * 3600.0;
inline constexpr int kMaxDirtSamples = 1 << 24;  // pixels one frame judged in one cell

inline bool ValidCoordinate(double v) { return std::isfinite(v) && std::abs(v) <= kMaxCoordinate; }
inline bool ValidInstant(double t) { return t >= kMinInstant && t < kMaxInstant; }

}  // namespace cleanmap::mapstore

// Small helpers that more than one of the map store's repositories needs. mapstore-internal.
#pragma once

#include <cmath>
#include <limits>

namespace cleanmap::mapstore {

// Unknown cells of a layer (never observed).
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline bool Finite(double v) { return std::isfinite(v); }

}  // namespace cleanmap::mapstore

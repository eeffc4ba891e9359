// Small helpers that more than one of the map store's repositories needs. mapstore-internal.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace cleanmap::mapstore {

// Unknown cells of a layer (never observed).
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline bool Finite(double v) { return std::isfinite(v); }

// A list of strings as one TEXT column, one per line (a token's site scopes, a site's opening
// hours), and back; the empty text is the empty list.
inline std::string JoinLines(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : "\n") + item;
  return out;
}

inline std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> out;
  for (size_t start = 0; start < text.size();) {
    const size_t end = std::min(text.find('\n', start), text.size());
    out.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

}  // namespace cleanmap::mapstore

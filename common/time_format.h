// Instants on the wire: RFC 3339 (`2026-03-29T01:30:00Z`, `...+02:00`, fractional seconds
// allowed) or plain Unix seconds (`1774747800.5`). Internally: double UTC seconds since the epoch.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace cleanmap {

// nullopt if text is neither form (or a field is out of range, e.g. month 13).
std::optional<double> ParseInstant(std::string_view text);
std::optional<double> ParseRfc3339(std::string_view text);
// ISO 8601 durations of days and time: `PT45M`, `PT1H30M`, `P1D`, `PT90S`, `PT0.5H`; seconds.
std::optional<double> ParseIsoDuration(std::string_view text);
// `YYYY-MM-DDTHH:MM:SS[.mmm]Z`; milliseconds only when t has a fractional part.
std::string FormatRfc3339(double t);

}  // namespace cleanmap

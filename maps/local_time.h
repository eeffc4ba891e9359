// Local calendar times of a site (its IANA time zone) to UTC instants, for plans made by the day.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace cleanmap::maps {

struct LocalDate {
  int year = 1970;
  unsigned month = 1, day = 1;
  int weekday = 3;  // 0 = Monday
};

// `YYYY-MM-DD`; nullopt if it is not a valid date in 1970-9999.
std::optional<LocalDate> ParseLocalDate(std::string_view text);

// The local day of instant `t` in `timezone` (which must be valid).
LocalDate LocalDateAt(const std::string& timezone, double t);

// The day `days` after `date` (before, for negative days).
LocalDate AddDays(const LocalDate& date, int days);

// The UTC instant of `seconds_of_day` after local midnight of `date` in `timezone` (which must
// be valid). A local time skipped by a daylight-saving change maps to the instant the clocks
// jumped to, one that occurs twice to its first occurrence; seconds_of_day may reach 86400 (the
// next midnight).
double LocalToUtc(const std::string& timezone, const LocalDate& date, double seconds_of_day);

// `HH:MM-HH:MM` as seconds of the day [begin, end); end may be 24:00. nullopt if malformed or
// not begin < end.
std::optional<std::pair<double, double>> ParseDailyWindow(std::string_view text);

}  // namespace cleanmap::maps

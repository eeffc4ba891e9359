// Hours of a site's week on its own clocks, as a manager writes them: "mon-sat 08:00-21:00",
// "sun 09:00-13:00". Used for the opening hours of a site (planning: nobody is expected while it
// is closed but whom the robot saw then) and the hours a robot may clean.
//
// A line names a day or a run of days (mon..sun; "fri-mon" wraps over the weekend) and one or
// more windows HH:MM-HH:MM, comma-separated, each within the day (24:00 ends one; a night across
// midnight is two windows on two days). Days no line names are closed.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cleanmap::maps {

// [begin, end) seconds of the local day, sorted and disjoint.
using DailyWindows = std::vector<std::pair<double, double>>;

struct WeeklyHours {
  std::array<DailyWindows, 7> days;  // 0 = Monday

  // Whether local seconds since Monday 00:00 (time_slots.h) fall in a window.
  bool Contains(double local_seconds_of_week) const;
  bool Empty() const;  // no window on any day
  bool operator==(const WeeklyHours&) const = default;
};

// Every day, all day.
WeeklyHours AllWeek();

// Parses the lines above. Windows that overlap or touch are merged. Throws InvalidInput naming
// the first bad line.
WeeklyHours ParseWeeklyHours(const std::vector<std::string>& lines);

// The canonical lines: one per run of consecutive days with the same windows, Monday first.
// ParseWeeklyHours(FormatWeeklyHours(h)) == h.
std::vector<std::string> FormatWeeklyHours(const WeeklyHours& hours);

// "mon".."sun" -> 0..6; nullopt otherwise.
std::optional<int> ParseWeekday(std::string_view name);
const char* WeekdayName(int day);  // 0..6

// Per slot of the week of `slot_minutes` (time_slots.h), whether `hours` contains its centre.
std::vector<bool> SlotsWithin(const WeeklyHours& hours, int slot_minutes);

}  // namespace cleanmap::maps

#include "maps/weekly_hours.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/errors.h"
#include "maps/local_time.h"
#include "maps/time_slots.h"

namespace cleanmap::maps {
namespace {

constexpr const char* kDayNames[] = {"mon", "tue", "wed", "thu", "fri", "sat", "sun"};
constexpr double kDaySeconds = 86400.0;

// Sorts and merges windows that overlap or touch.
void Normalise(DailyWindows* windows) {
  std::sort(windows->begin(), windows->end());
  DailyWindows merged;
  for (const auto& w : *windows) {
    if (!merged.empty() && w.first <= merged.back().second) {
      merged.back().second = std::max(merged.back().second, w.second);
    } else {
      merged.push_back(w);
    }
  }
  *windows = std::move(merged);
}

// "mon" or "fri-mon": the days, in order from the first.
std::optional<std::vector<int>> ParseDays(std::string_view text) {
  const size_t dash = text.find('-');
  const auto first = ParseWeekday(text.substr(0, dash));
  const auto last = dash == std::string_view::npos ? first : ParseWeekday(text.substr(dash + 1));
  if (!first || !last) return std::nullopt;
  std::vector<int> days;
  for (int d = *first;; d = (d + 1) % 7) {
    days.push_back(d);
    if (d == *last) break;
  }
  return days;
}

std::optional<DailyWindows> ParseWindows(std::string_view text) {
  DailyWindows windows;
  while (!text.empty()) {
    const size_t comma = text.find(',');
    const auto window = ParseDailyWindow(text.substr(0, comma));
    if (!window) return std::nullopt;
    windows.push_back(*window);
    if (comma == std::string_view::npos) break;
    text.remove_prefix(comma + 1);
    if (text.empty()) return std::nullopt;  // a trailing comma
  }
  if (windows.empty()) return std::nullopt;
  return windows;
}

std::string Clock(double seconds_of_day) {
  const auto minutes = static_cast<int>(std::clamp(std::lround(seconds_of_day / 60.0), 0L, 1440L));
  char text[16];
  std::snprintf(text, sizeof text, "%02d:%02d", minutes / 60, minutes % 60);
  return text;
}

std::string FormatWindows(const DailyWindows& windows) {
  std::string text;
  for (const auto& [begin, end] : windows) {
    if (!text.empty()) text += ',';
    text += Clock(begin) + "-" + Clock(end);
  }
  return text;
}

}  // namespace

bool WeeklyHours::Contains(double local_seconds_of_week) const {
  const double s = std::fmod(std::fmod(local_seconds_of_week, 7 * kDaySeconds) + 7 * kDaySeconds,
                             7 * kDaySeconds);
  const auto day = std::min(6, static_cast<int>(s / kDaySeconds));
  const double of_day = s - day * kDaySeconds;
  return std::any_of(days[static_cast<size_t>(day)].begin(), days[static_cast<size_t>(day)].end(),
                     [&](const auto& w) { return of_day >= w.first && of_day < w.second; });
}

bool WeeklyHours::Empty() const {
  return std::all_of(days.begin(), days.end(), [](const DailyWindows& d) { return d.empty(); });
}

WeeklyHours AllWeek() {
  WeeklyHours h;
  for (auto& day : h.days) day = {{0.0, kDaySeconds}};
  return h;
}

WeeklyHours ParseWeeklyHours(const std::vector<std::string>& lines) {
  WeeklyHours hours;
  for (const std::string& line : lines) {
    const size_t space = line.find(' ');
    const auto days = space == std::string::npos ? std::nullopt : ParseDays(line.substr(0, space));
    const auto windows =
        days ? ParseWindows(std::string_view(line).substr(space + 1)) : std::nullopt;
    if (!windows) {
      throw InvalidInput("\"" + line +
                         "\" is not DAY[-DAY] HH:MM-HH:MM[,HH:MM-HH:MM...] (days mon..sun, each "
                         "window starting before it ends)");
    }
    for (const int d : *days) {
      auto& day = hours.days[static_cast<size_t>(d)];
      day.insert(day.end(), windows->begin(), windows->end());
    }
  }
  for (auto& day : hours.days) Normalise(&day);
  return hours;
}

std::vector<std::string> FormatWeeklyHours(const WeeklyHours& hours) {
  std::vector<std::string> lines;
  for (int d = 0; d < 7;) {
    int last = d;
    while (last + 1 < 7 &&
           hours.days[static_cast<size_t>(last + 1)] == hours.days[static_cast<size_t>(d)]) {
      ++last;
    }
    if (!hours.days[static_cast<size_t>(d)].empty()) {
      std::string days = kDayNames[d];
      if (last > d) days += std::string("-") + kDayNames[last];
      lines.push_back(days + " " + FormatWindows(hours.days[static_cast<size_t>(d)]));
    }
    d = last + 1;
  }
  return lines;
}

std::optional<int> ParseWeekday(std::string_view name) {
  for (int d = 0; d < 7; ++d) {
    if (name == kDayNames[d]) return d;
  }
  return std::nullopt;
}

const char* WeekdayName(int day) { return kDayNames[day]; }

std::vector<bool> SlotsWithin(const WeeklyHours& hours, int slot_minutes) {
  std::vector<bool> within(static_cast<size_t>(kMinutesPerWeek / slot_minutes));
  for (size_t s = 0; s < within.size(); ++s) {
    within[s] = hours.Contains((static_cast<double>(s) + 0.5) * slot_minutes * 60.0);
  }
  return within;
}

}  // namespace cleanmap::maps

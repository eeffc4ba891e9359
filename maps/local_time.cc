#include "maps/local_time.h"

#include <date/tz.h>

#include <charconv>
#include <cmath>

namespace cleanmap::maps {
namespace {

bool Digits(std::string_view s, int* out) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && p == s.data() + s.size();
}

std::optional<double> ParseClock(std::string_view s) {
  int h = 0, m = 0;
  if (s.size() != 5 || s[2] != ':' || !Digits(s.substr(0, 2), &h) || !Digits(s.substr(3, 2), &m)) {
    return std::nullopt;
  }
  if (m > 59 || h > 24 || (h == 24 && m != 0)) return std::nullopt;
  return h * 3600.0 + m * 60.0;
}

}  // namespace

std::optional<LocalDate> ParseLocalDate(std::string_view text) {
  int y = 0, m = 0, d = 0;
  if (text.size() != 10 || text[4] != '-' || text[7] != '-' || !Digits(text.substr(0, 4), &y) ||
      !Digits(text.substr(5, 2), &m) || !Digits(text.substr(8, 2), &d)) {
    return std::nullopt;
  }
  const date::year_month_day ymd{date::year{y}, date::month{static_cast<unsigned>(m)},
                                 date::day{static_cast<unsigned>(d)}};
  if (!ymd.ok() || y < 1970 || y > 9999) return std::nullopt;
  const date::weekday wd{date::sys_days{ymd}};
  return LocalDate{y, static_cast<unsigned>(m), static_cast<unsigned>(d),
                   static_cast<int>((wd.c_encoding() + 6) % 7)};
}

namespace {

LocalDate FromDays(date::sys_days days) {
  const date::year_month_day ymd{days};
  const date::weekday wd{days};
  return LocalDate{static_cast<int>(ymd.year()), static_cast<unsigned>(ymd.month()),
                   static_cast<unsigned>(ymd.day()), static_cast<int>((wd.c_encoding() + 6) % 7)};
}

}  // namespace

LocalDate LocalDateAt(const std::string& timezone, double t) {
  const auto* zone = date::locate_zone(timezone);
  const date::sys_seconds sys{std::chrono::seconds(static_cast<int64_t>(std::floor(t)))};
  const auto local = zone->to_local(sys);
  return FromDays(date::sys_days{date::floor<date::days>(local).time_since_epoch()});
}

LocalDate AddDays(const LocalDate& d, int days) {
  const date::year_month_day ymd{date::year{d.year}, date::month{d.month}, date::day{d.day}};
  return FromDays(date::sys_days{ymd} + date::days{days});
}

double LocalToUtc(const std::string& timezone, const LocalDate& date_in, double seconds_of_day) {
  const date::year_month_day ymd{date::year{date_in.year}, date::month{date_in.month},
                                 date::day{date_in.day}};
  const auto* zone = date::locate_zone(timezone);
  const auto whole = static_cast<int64_t>(std::floor(seconds_of_day));
  const date::local_seconds local = date::local_days{ymd} + std::chrono::seconds(whole);
  const auto info = zone->get_info(local);
  std::chrono::sys_seconds sys;
  if (info.result == date::local_info::nonexistent) {
    sys = info.second.begin;  // the clocks jumped over it
  } else {
    sys = zone->to_sys(local, date::choose::earliest);
  }
  return static_cast<double>(sys.time_since_epoch().count()) +
         (seconds_of_day - static_cast<double>(whole));
}

std::optional<std::pair<double, double>> ParseDailyWindow(std::string_view text) {
  const size_t dash = text.find('-');
  if (dash == std::string_view::npos) return std::nullopt;
  const auto a = ParseClock(text.substr(0, dash)), b = ParseClock(text.substr(dash + 1));
  if (!a || !b || !(*a < *b)) return std::nullopt;
  return std::pair{*a, *b};
}

}  // namespace cleanmap::maps

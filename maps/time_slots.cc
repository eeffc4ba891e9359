#include "maps/time_slots.h"

#include <date/tz.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/errors.h"

namespace cleanmap::maps {
namespace {

constexpr std::array<std::string_view, 7> kDayNames = {"mon", "tue", "wed", "thu",
                                                       "fri", "sat", "sun"};
constexpr int64_t kSecondsPerDay = 86400;

int64_t FloorDiv64(int64_t a, int64_t b) {
  const int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}

}  // namespace

struct SlotScheme::Zone {
  const date::time_zone* tz = nullptr;
};

bool IsValidSlotMinutes(int slot_minutes) {
  return slot_minutes > 0 && slot_minutes <= 1440 && 1440 % slot_minutes == 0;
}

SlotScheme::SlotScheme(std::string_view timezone, int slot_minutes)
    : timezone_(timezone), slot_minutes_(slot_minutes), zone_(std::make_unique<Zone>()) {
  if (!IsValidSlotMinutes(slot_minutes)) {
    throw InvalidInput("slot length " + std::to_string(slot_minutes) +
                       " min must be a positive divisor of 1440 (a day)");
  }
  try {
    zone_->tz = date::locate_zone(timezone_);
  } catch (const std::exception&) {
    throw InvalidInput("unknown IANA time zone '" + timezone_ + "'");
  }
}

SlotScheme::~SlotScheme() = default;
SlotScheme::SlotScheme(const SlotScheme& other)
    : timezone_(other.timezone_),
      slot_minutes_(other.slot_minutes_),
      zone_(std::make_unique<Zone>(*other.zone_)) {}
SlotScheme& SlotScheme::operator=(const SlotScheme& other) {
  if (this != &other) {
    timezone_ = other.timezone_;
    slot_minutes_ = other.slot_minutes_;
    zone_ = std::make_unique<Zone>(*other.zone_);
  }
  return *this;
}

int SlotScheme::SlotAt(double t) const {
  const date::sys_seconds utc{std::chrono::seconds{static_cast<int64_t>(std::floor(t))}};
  const date::sys_info info = zone_->tz->get_info(utc);
  const int64_t local = utc.time_since_epoch().count() + info.offset.count();
  const int64_t day = FloorDiv64(local, kSecondsPerDay);
  const int64_t second_of_day = local - day * kSecondsPerDay;
  // 1970-01-01 was a Thursday: Monday-based weekday is (day + 3) mod 7.
  const int64_t weekday = ((day + 3) % 7 + 7) % 7;
  const int64_t minute_of_week = weekday * 1440 + second_of_day / 60;
  return static_cast<int>(minute_of_week / slot_minutes_);
}

double SlotScheme::LocalSecondsOfWeek(double t) const {
  const double whole = std::floor(t);
  const date::sys_seconds utc{std::chrono::seconds{static_cast<int64_t>(whole)}};
  const int64_t local = utc.time_since_epoch().count() + zone_->tz->get_info(utc).offset.count();
  const int64_t day = FloorDiv64(local, kSecondsPerDay);
  const int64_t weekday = ((day + 3) % 7 + 7) % 7;
  return static_cast<double>(weekday * kSecondsPerDay + (local - day * kSecondsPerDay)) +
         (t - whole);
}

double SlotScheme::NextBoundary(double t) const {
  const int64_t whole = static_cast<int64_t>(std::floor(t));
  const date::sys_seconds utc{std::chrono::seconds{whole}};
  const date::sys_info info = zone_->tz->get_info(utc);
  const int64_t offset = info.offset.count();
  const int64_t slot_seconds = int64_t{slot_minutes_} * 60;
  // Within one sys_info the offset is fixed, so local slot boundaries are plain multiples.
  const int64_t next_local = (FloorDiv64(whole + offset, slot_seconds) + 1) * slot_seconds;
  const int64_t candidate = next_local - offset;
  const int64_t transition = info.end.time_since_epoch().count();
  return static_cast<double>(candidate < transition ? candidate : transition);
}

std::string SlotScheme::Label(int slot) const {
  const int minute_of_week = slot * slot_minutes_;
  const int day = minute_of_week / 1440;
  const int hour = (minute_of_week % 1440) / 60;
  const int minute = minute_of_week % 60;
  char buf[16];
  if (slot_minutes_ % 60 == 0) {
    std::snprintf(buf, sizeof buf, "%s-%02d", kDayNames[day % 7].data(), hour);
  } else {
    std::snprintf(buf, sizeof buf, "%s-%02d:%02d", kDayNames[day % 7].data(), hour, minute);
  }
  return buf;
}

std::optional<int> SlotScheme::ParseLabel(std::string_view label) const {
  auto digits2 = [](std::string_view s) -> std::optional<int> {
    if (s.size() != 2 || s[0] < '0' || s[0] > '9' || s[1] < '0' || s[1] > '9') return std::nullopt;
    return (s[0] - '0') * 10 + (s[1] - '0');
  };
  if (label.size() < 6 || label[3] != '-') return std::nullopt;
  int day = -1;
  for (int d = 0; d < 7; ++d) {
    if (label.substr(0, 3) == kDayNames[d]) day = d;
  }
  if (day < 0) return std::nullopt;
  const auto hour = digits2(label.substr(4, 2));
  if (!hour || *hour > 23) return std::nullopt;
  int minute = 0;
  if (label.size() == 9 && label[6] == ':') {
    const auto m = digits2(label.substr(7, 2));
    if (!m || *m > 59) return std::nullopt;
    minute = *m;
  } else if (label.size() != 6) {
    return std::nullopt;
  }
  const int minute_of_week = day * 1440 + *hour * 60 + minute;
  if (minute_of_week % slot_minutes_ != 0) return std::nullopt;  // not a slot start of this scheme
  const int slot = minute_of_week / slot_minutes_;
  if (Label(slot) != label) return std::nullopt;  // e.g. `mon-00:00` where `mon-00` is canonical
  return slot;
}

}  // namespace cleanmap::maps

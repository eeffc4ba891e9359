// Time slots: a site's week divided into equal slots of local (wall-clock) time.
//
// Instants are UTC seconds since the Unix epoch (double, sub-second allowed). Slots are computed in
// the site's IANA time zone, so `mon-08` is 08:00-09:00 on the site's clocks in summer and in
// winter alike. On a daylight-saving change the affected slot is shorter (spring forward: the
// skipped local hour has no instants) or longer (fall back: both repeats of the local hour belong
// to the same hourly slot).
//
// Slot index s in [0, slot_count()) counts from Monday 00:00 local time; labels are `mon-00` ...
// `sun-23` for slots that are whole hours and `mon-00:30` style otherwise.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace cleanmap::maps {

inline constexpr int kMinutesPerWeek = 7 * 24 * 60;

class SlotScheme {
 public:
  // Throws InvalidInput for an unknown time zone or a slot length that does not divide a day.
  SlotScheme(std::string_view timezone, int slot_minutes);
  ~SlotScheme();
  SlotScheme(const SlotScheme&);
  SlotScheme& operator=(const SlotScheme&);

  const std::string& timezone() const { return timezone_; }
  int slot_minutes() const { return slot_minutes_; }
  int slot_count() const { return kMinutesPerWeek / slot_minutes_; }

  // The slot that contains instant t.
  int SlotAt(double t) const;
  // Seconds since Monday 00:00 local time at instant t, in [0, 7 days).
  double LocalSecondsOfWeek(double t) const;
  // The smallest instant > t at which the slot can change (a local slot boundary or a UTC-offset
  // change of the zone, whichever comes first). The slot is constant on [t, NextBoundary(t)).
  double NextBoundary(double t) const;

  std::string Label(int slot) const;
  // Parses a label of this scheme (`tue-14`, `tue-14:30`); nullopt if it is not one.
  std::optional<int> ParseLabel(std::string_view label) const;

  // Calls f(slot, begin, end) for consecutive pieces covering [t0, t1) with constant slot.
  template <typename F>
  void ForEachPiece(double t0, double t1, F&& f) const {
    while (t0 < t1) {
      const double boundary = NextBoundary(t0);
      const double end = boundary < t1 ? boundary : t1;
      f(SlotAt(t0), t0, end);
      t0 = end;
    }
  }

 private:
  struct Zone;  // wraps the date/tz zone so its header stays out of this one
  std::string timezone_;
  int slot_minutes_;
  std::unique_ptr<Zone> zone_;
};

// True if slot_minutes is a valid slot length (positive, divides 24 h).
bool IsValidSlotMinutes(int slot_minutes);

}  // namespace cleanmap::maps

// Slot means that share structure across days.
//
// A site's week is divided into slots (maps/time_slots.h), and the robot rarely sees all of them:
// a robot that has come Monday to Thursday has never seen a Friday. Routines follow the clock of
// the day far more than the day of the week (the lunch peak is at lunch every day), so a slot of
// the week that was never observed takes the mean of the same time of day on the days of the
// same kind (Monday to Friday, or the weekend), then on any day, before the overall mean.
//
// When the site's opening hours are known, a slot is open if they contain its centre
// (maps::SlotsWithin). Open slots pool only with open ones, so a Sunday afternoon the shop is shut
// is not predicted from weekday afternoons; a closed slot never watched takes the mean of the
// closed slots that were (night staff, cleaners), and nobody if none was.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "maps/mission_data.h"

namespace cleanmap::planning {

enum class SlotPool { kSlot, kSameKindOfDay, kAnyDay, kAll, kClosed };
const char* ToString(SlotPool pool);

int SlotsPerDay(int slot_minutes);
// True if open_slots (per slot of the week) is empty (the hours are not known) or says so.
bool SlotOpen(const std::vector<bool>& open_slots, int slot);
// The site's open slots (maps::SlotsWithin its opening hours); empty when it has none.
std::vector<bool> OpenSlots(const maps::Site& site);

// Saturday or Sunday (slots count from Monday 00:00).
bool IsWeekendSlot(int slot, int slots_per_day);
// The slots at the same time of day as `slot`, Monday to Sunday.
std::array<int, 7> SameTimeOfDay(int slot, int slots_per_day);

// Weighted means per slot of the week, with the pooled fallbacks above.
class PooledSlotMean {
 public:
  // `open_slots`: per slot of the week, whether the site is open then; empty when not known.
  explicit PooledSlotMean(int slot_minutes, std::vector<bool> open_slots = {});

  // Adds weight x value observed in `slot` (value_sum = weight x value).
  void Add(int slot, double value_sum, double weight);

  struct Estimate {
    double value = 0.0;
    double weight = 0.0;  // the observation behind it
    SlotPool pool = SlotPool::kSlot;
  };
  // The mean of the narrowest pool with any weight; nullopt when nothing was added at all to an
  // open slot's pools. A closed slot always has an estimate (kClosed: 0 if no closed slot was
  // watched).
  std::optional<Estimate> At(int slot) const;
  // Only pooled fallbacks: what the slot would get if it had never been observed.
  std::optional<Estimate> PooledAt(int slot) const;

  int slots_per_day() const { return slots_per_day_; }
  bool Open(int slot) const;  // true when the opening hours are not known

 private:
  struct Sum {
    double value = 0.0, weight = 0.0;
  };
  static std::optional<Estimate> From(const Sum& s, SlotPool pool);
  size_t KindIndex(int slot) const;  // into by_kind_of_day_

  int slots_per_day_;
  std::vector<bool> open_slots_;     // empty: all open
  std::vector<Sum> by_slot_;         // slot of the week
  std::vector<Sum> by_kind_of_day_;  // [weekend][slot of day]
  std::vector<Sum> by_time_of_day_;  // slot of day
  Sum all_;                          // of the open slots
  Sum closed_;                       // of the closed slots
};

}  // namespace cleanmap::planning

// Slot means that share structure across days.
//
// A site's week is divided into slots (maps/time_slots.h), and the robot rarely sees all of them:
// a robot that has come Monday to Thursday has never seen a Friday. Routines follow the clock of
// the day far more than the day of the week (the lunch peak is at lunch every day), so a slot of
// the week that was never observed takes the mean of the same time of day on the days of the
// same kind (Monday to Friday, or the weekend), then on any day, before the overall mean.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

namespace cleanmap::planning {

enum class SlotPool { kSlot, kSameKindOfDay, kAnyDay, kAll };
const char* ToString(SlotPool pool);

int SlotsPerDay(int slot_minutes);
// Saturday or Sunday (slots count from Monday 00:00).
bool IsWeekendSlot(int slot, int slots_per_day);
// The slots at the same time of day as `slot`, Monday to Sunday.
std::array<int, 7> SameTimeOfDay(int slot, int slots_per_day);

// Weighted means per slot of the week, with the pooled fallbacks above.
class PooledSlotMean {
 public:
  explicit PooledSlotMean(int slot_minutes);

  // Adds weight x value observed in `slot` (value_sum = weight x value).
  void Add(int slot, double value_sum, double weight);

  struct Estimate {
    double value = 0.0;
    double weight = 0.0;  // the observation behind it
    SlotPool pool = SlotPool::kSlot;
  };
  // The mean of the narrowest pool with any weight; nullopt when nothing was added at all.
  std::optional<Estimate> At(int slot) const;
  // Only pooled fallbacks: what the slot would get if it had never been observed.
  std::optional<Estimate> PooledAt(int slot) const;

  int slots_per_day() const { return slots_per_day_; }

 private:
  struct Sum {
    double value = 0.0, weight = 0.0;
  };
  static std::optional<Estimate> From(const Sum& s, SlotPool pool);
  size_t KindIndex(int slot) const;  // into by_kind_of_day_

  int slots_per_day_;
  std::vector<Sum> by_slot_;         // slot of the week
  std::vector<Sum> by_kind_of_day_;  // [weekend][slot of day]
  std::vector<Sum> by_time_of_day_;  // slot of day
  Sum all_;
};

}  // namespace cleanmap::planning

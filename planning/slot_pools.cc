#include "planning/slot_pools.h"

#include <algorithm>

#include "maps/weekly_hours.h"
#include "maps/zone_presence.h"

namespace cleanmap::planning {

const char* ToString(SlotPool pool) {
  switch (pool) {
    case SlotPool::kSameKindOfDay:
      return "same_kind_of_day";
    case SlotPool::kAnyDay:
      return "any_day";
    case SlotPool::kAll:
      return "all";
    case SlotPool::kClosed:
      return "closed";
    case SlotPool::kSlot:
      break;
  }
  return "slot";
}

bool SlotOpen(const std::vector<bool>& open_slots, int slot) {
  return maps::SlotIsOpen(open_slots, slot);
}

std::vector<bool> OpenSlots(const maps::Site& site) { return maps::OpenSlotsOf(site); }

int SlotsPerDay(int slot_minutes) { return std::max(1, 24 * 60 / std::max(1, slot_minutes)); }

bool IsWeekendSlot(int slot, int slots_per_day) { return slot / slots_per_day >= 5; }

std::array<int, 7> SameTimeOfDay(int slot, int slots_per_day) {
  std::array<int, 7> slots{};
  for (int day = 0; day < 7; ++day) slots[day] = day * slots_per_day + slot % slots_per_day;
  return slots;
}

PooledSlotMean::PooledSlotMean(int slot_minutes, std::vector<bool> open_slots)
    : slots_per_day_(SlotsPerDay(slot_minutes)),
      open_slots_(std::move(open_slots)),
      by_slot_(static_cast<size_t>(7 * slots_per_day_)),
      by_kind_of_day_(static_cast<size_t>(2 * slots_per_day_)),
      by_time_of_day_(static_cast<size_t>(slots_per_day_)) {}

size_t PooledSlotMean::KindIndex(int slot) const {
  const int kind = IsWeekendSlot(slot, slots_per_day_) ? 1 : 0;
  return static_cast<size_t>(kind * slots_per_day_ + slot % slots_per_day_);
}

bool PooledSlotMean::Open(int slot) const { return SlotOpen(open_slots_, slot); }

void PooledSlotMean::Add(int slot, double value_sum, double weight) {
  if (slot < 0 || slot >= static_cast<int>(by_slot_.size()) || !(weight > 0)) return;
  std::vector<Sum*> sums{&by_slot_[static_cast<size_t>(slot)], &closed_};
  if (Open(slot)) {
    sums = {&by_slot_[static_cast<size_t>(slot)], &by_kind_of_day_[KindIndex(slot)],
            &by_time_of_day_[static_cast<size_t>(slot % slots_per_day_)], &all_};
  }
  for (Sum* s : sums) {
    s->value += value_sum;
    s->weight += weight;
  }
}

std::optional<PooledSlotMean::Estimate> PooledSlotMean::From(const Sum& s, SlotPool pool) {
  if (!(s.weight > 0)) return std::nullopt;
  return Estimate{s.value / s.weight, s.weight, pool};
}

std::optional<PooledSlotMean::Estimate> PooledSlotMean::At(int slot) const {
  if (slot < 0 || slot >= static_cast<int>(by_slot_.size())) return From(all_, SlotPool::kAll);
  if (auto e = From(by_slot_[static_cast<size_t>(slot)], SlotPool::kSlot)) return e;
  return PooledAt(slot);
}

std::optional<PooledSlotMean::Estimate> PooledSlotMean::PooledAt(int slot) const {
  if (slot < 0 || slot >= static_cast<int>(by_slot_.size())) return From(all_, SlotPool::kAll);
  if (!Open(slot))
    return From(closed_, SlotPool::kClosed).value_or(Estimate{0.0, 0.0, SlotPool::kClosed});
  if (auto e = From(by_kind_of_day_[KindIndex(slot)], SlotPool::kSameKindOfDay)) return e;
  if (auto e =
          From(by_time_of_day_[static_cast<size_t>(slot % slots_per_day_)], SlotPool::kAnyDay)) {
    return e;
  }
  return From(all_, SlotPool::kAll);
}

}  // namespace cleanmap::planning

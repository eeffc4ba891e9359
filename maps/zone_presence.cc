#include "maps/zone_presence.h"

#include "maps/weekly_hours.h"
#include "maps/zone_cells.h"

namespace cleanmap::maps {

void AddZonePresence(const std::vector<geometry::CellIndex>& cells, const TiledLayer& observed,
                     const TiledLayer& person_seconds, ZonePresenceSums* sums) {
  for (const geometry::CellIndex& c : cells) {
    const double seen = observed.Get(c);
    if (!(seen > 0.0)) continue;
    ++sums->observed_cells;
    sums->observed_seconds += seen;
    sums->presence += person_seconds.Get(c) / seen;
  }
}

void AddZoneDirt(const std::vector<geometry::CellIndex>& cells, const TiledLayer& dirt_observed,
                 const TiledLayer& dirt_dirty, ZoneSlotSums* sums) {
  for (const geometry::CellIndex& c : cells) {
    const double seen = dirt_observed.Get(c);
    if (!(seen > 0.0)) continue;
    ++sums->dirt_observed_cells;
    sums->dirt_frequency += dirt_dirty.Get(c) / seen;
  }
}

std::vector<bool> OpenSlotsOf(const Site& site) {
  if (!site.opening_hours) return {};
  return SlotsWithin(*site.opening_hours, site.slot_minutes);
}

bool SlotIsOpen(const std::vector<bool>& open_slots, int slot) {
  return open_slots.empty() || slot < 0 || static_cast<size_t>(slot) >= open_slots.size() ||
         open_slots[static_cast<size_t>(slot)];
}

std::map<int, double> SlotSampleTimes(const SlotScheme& slots, double start, double end) {
  std::map<int, std::pair<double, double>> spans;  // slot -> (time-weighted sum, length)
  slots.ForEachPiece(start, end, [&](int slot, double a, double b) {
    auto& span = spans[slot];
    span.first += 0.5 * (a + b) * (b - a);
    span.second += b - a;
  });
  std::map<int, double> out;
  for (const auto& [slot, span] : spans) {
    if (span.second > 0) out[slot] = span.first / span.second;
  }
  return out;
}

ZonePresenceSample SampleOf(const ZonePresenceSums& sums, int cell_count, int slot, double t) {
  ZonePresenceSample s;
  s.t = t;
  s.slot = slot;
  if (sums.observed_cells > 0 && cell_count > 0) {
    s.value = sums.presence * cell_count / sums.observed_cells;
    s.weight = sums.observed_seconds / cell_count;
  }
  return s;
}

std::vector<ZoneMissionSums> ZoneSumsOf(const std::vector<Zone>& zones,
                                        const geometry::GridGeometry& geometry,
                                        const MissionContribution& contribution,
                                        const std::map<int, double>& sample_times) {
  static const TiledLayer kEmpty;
  std::vector<ZoneMissionSums> out;
  for (const Zone& zone : zones) {
    const std::vector<geometry::CellIndex> cells = ZoneCells(zone.polygon, geometry);
    for (const auto& [key, observed] : contribution) {
      if (key.first != StoredLayer::kObservedSeconds || key.second == kMissionOnlySlot) continue;
      const auto people = contribution.find({StoredLayer::kPersonSeconds, key.second});
      const auto when = sample_times.find(key.second);
      if (when == sample_times.end()) continue;
      ZoneMissionSums z{zone.name, key.second, {}, when->second};
      AddZonePresence(cells, observed, people == contribution.end() ? kEmpty : people->second,
                      &z.sums);
      if (z.sums.observed_cells > 0) out.push_back(std::move(z));
    }
  }
  return out;
}

}  // namespace cleanmap::maps

// A zone's share of presence layers, reduced to three sums. What planning learns about people
// per zone comes from these per mission and slot (planning/planner.h); kept at each mission's
// end (mapstore), they spare every later answer from reading every mission's layers again.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "geometry/grid_geometry.h"
#include "maps/mission_contribution.h"
#include "maps/mission_data.h"
#include "maps/presence_moments.h"
#include "maps/tiled_layer.h"
#include "maps/time_slots.h"

namespace cleanmap::maps {

struct ZonePresenceSums {
  int observed_cells = 0;         // zone cells with observed seconds > 0
  double observed_seconds = 0.0;  // summed over those cells
  double presence = 0.0;          // summed over those cells: person-seconds / observed seconds
};

// Adds `cells`' share of the two layers to `sums`.
void AddZonePresence(const std::vector<geometry::CellIndex>& cells, const TiledLayer& observed,
                     const TiledLayer& person_seconds, ZonePresenceSums* sums);

// A zone's share of one slot's aggregates (or, for dirt, of the whole week's): its people as
// above and its dirt: the zone cells some mission saw the floor of, and the sum over those of
// the fraction of their missions that found them dirty.
struct ZoneSlotSums {
  ZonePresenceSums presence;
  int dirt_observed_cells = 0;
  double dirt_frequency = 0.0;
  bool Empty() const { return presence.observed_cells == 0 && dirt_observed_cells == 0; }
};
// The slot ZoneSlotSums of dirt pooled over the week is stored under (the slots count from 0).
inline constexpr int kWholeWeekSlot = -1;

// Adds `cells`' share of the two dirt layers (missions that saw the floor, found it dirty).
void AddZoneDirt(const std::vector<geometry::CellIndex>& cells, const TiledLayer& dirt_observed,
                 const TiledLayer& dirt_dirty, ZoneSlotSums* sums);

// One zone's sums over one mission's contribution to one slot, and when they were seen: the
// middle of the mission's time in the slot (SlotSampleTimes).
struct ZoneMissionSums {
  std::string zone;
  int slot = 0;
  ZonePresenceSums sums;
  double t = 0.0;
};

// The site's open slots (SlotsWithin its opening hours), empty when they are not known; and
// whether a slot is open by them (every slot is when they are not known, and any slot outside
// the week).
std::vector<bool> OpenSlotsOf(const Site& site);
bool SlotIsOpen(const std::vector<bool>& open_slots, int slot);

// Per slot a mission over [start, end) spans, the middle of its time in the slot.
std::map<int, double> SlotSampleTimes(const SlotScheme& slots, double start, double end);

// Per zone and slot of `contribution` where the zone saw anything (observed_cells > 0), at the
// slot's time in `sample_times`; slots without one (outside the mission's span) are left out.
std::vector<ZoneMissionSums> ZoneSumsOf(const std::vector<Zone>& zones,
                                        const geometry::GridGeometry& geometry,
                                        const MissionContribution& contribution,
                                        const std::map<int, double>& sample_times);

// The zone's presence sample of one row: its observed cells' presence scaled up to the zone's
// `cell_count` cells (people assumed as dense where it was not observed), weighted by the
// observed seconds per zone cell.
ZonePresenceSample SampleOf(const ZonePresenceSums& sums, int cell_count, int slot, double t);

}  // namespace cleanmap::maps

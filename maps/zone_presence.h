// A zone's share of presence layers, reduced to three sums. What planning learns about people
// per zone comes from these per mission and slot (planning/planner.h); kept at each mission's
// end (mapstore), they spare every later answer from reading every mission's layers again.
#pragma once

#include <string>
#include <vector>

#include "geometry/grid_geometry.h"
#include "maps/mission_contribution.h"
#include "maps/mission_data.h"
#include "maps/tiled_layer.h"

namespace cleanmap::maps {

struct ZonePresenceSums {
  int observed_cells = 0;         // zone cells with observed seconds > 0
  double observed_seconds = 0.0;  // summed over those cells
  double presence = 0.0;          // summed over those cells: person-seconds / observed seconds
};

// Adds `cells`' share of the two layers to `sums`.
void AddZonePresence(const std::vector<geometry::CellIndex>& cells, const TiledLayer& observed,
                     const TiledLayer& person_seconds, ZonePresenceSums* sums);

// One zone's sums over one mission's contribution to one slot.
struct ZoneMissionSums {
  std::string zone;
  int slot = 0;
  ZonePresenceSums sums;
};

// Per zone and slot of `contribution` where the zone saw anything (observed_cells > 0).
std::vector<ZoneMissionSums> ZoneSumsOf(const std::vector<Zone>& zones,
                                        const geometry::GridGeometry& geometry,
                                        const MissionContribution& contribution);

}  // namespace cleanmap::maps

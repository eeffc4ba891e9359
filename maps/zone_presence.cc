#include "maps/zone_presence.h"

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

std::vector<ZoneMissionSums> ZoneSumsOf(const std::vector<Zone>& zones,
                                        const geometry::GridGeometry& geometry,
                                        const MissionContribution& contribution) {
  static const TiledLayer kEmpty;
  std::vector<ZoneMissionSums> out;
  for (const Zone& zone : zones) {
    const std::vector<geometry::CellIndex> cells = ZoneCells(zone.polygon, geometry);
    for (const auto& [key, observed] : contribution) {
      if (key.first != StoredLayer::kObservedSeconds || key.second == kMissionOnlySlot) continue;
      const auto people = contribution.find({StoredLayer::kPersonSeconds, key.second});
      ZoneMissionSums z{zone.name, key.second, {}};
      AddZonePresence(cells, observed, people == contribution.end() ? kEmpty : people->second,
                      &z.sums);
      if (z.sums.observed_cells > 0) out.push_back(std::move(z));
    }
  }
  return out;
}

}  // namespace cleanmap::maps

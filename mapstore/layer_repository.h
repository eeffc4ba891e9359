// The tiled layers: per site and slot the aggregate of every mission (slot_tiles), and beside it
// each mission's own contribution (mission_tiles), so that replacing a contribution moves the
// aggregate by exactly the difference and nothing is counted twice. mapstore-internal.
//
// Like every repository here, it only runs SQL: the caller (MapStore) holds its mutex and, for
// writes, an open Transaction; it never locks, opens transactions or calls another repository.
// In particular StoreContribution does not bump the site's data version: the caller does.
#pragma once

#include <map>
#include <set>
#include <string>
#include <utility>

#include "geometry/grid_geometry.h"
#include "maps/layers.h"
#include "maps/mission_contribution.h"
#include "maps/tiled_layer.h"

namespace cleanmap::mapstore {

class Database;

class LayerRepository {
 public:
  explicit LayerRepository(Database& db) : db_(db) {}

  // Replaces the mission's stored contribution by `fresh`; the slot aggregates move by exactly
  // the difference. Returns the slots whose aggregates moved, and whether a dirt layer did.
  struct AggregatesMoved {
    std::set<int> slots;
    bool dirt = false;
  };
  AggregatesMoved StoreContribution(const std::string& site_id, const std::string& mission_id,
                                    const maps::MissionContribution& fresh);

  // The aggregate of one stored layer for one slot (fill 0).
  maps::TiledLayer ReadSlotLayer(const std::string& site_id, maps::StoredLayer layer, int slot);
  // A mission's contribution to a stored layer, summed over the slots it touched (fill 0; NaN
  // for the mission-only layers).
  maps::TiledLayer ReadMissionLayer(const std::string& mission_id, maps::StoredLayer layer);
  // Every slot's aggregate of one stored layer over tiles in [min, max] (inclusive).
  std::map<int, maps::TiledLayer> ReadSlotLayers(const std::string& site_id,
                                                 maps::StoredLayer layer, geometry::TileIndex min,
                                                 geometry::TileIndex max);
  // The mission's stored contribution to the per-slot observed-seconds and person-seconds layers
  // (what maps::ZoneSumsOf reduces).
  maps::MissionContribution ReadMissionPresence(const std::string& mission_id);
  // The site's per-mission contributions to one slot layer over the tile box, by (mission, slot).
  std::map<std::pair<std::string, int>, maps::TiledLayer> ReadMissionSlotLayers(
      const std::string& site_id, maps::StoredLayer layer, geometry::TileIndex min,
      geometry::TileIndex max);

 private:
  Database& db_;
};

}  // namespace cleanmap::mapstore

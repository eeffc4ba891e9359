#include "mapstore/layer_repository.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>

#include "mapstore/database.h"
#include "mapstore/store_util.h"

namespace cleanmap::mapstore {
namespace {

using TileKey = std::tuple<int, int, int32_t, int32_t>;  // layer, slot, ti, tj
using TileDelta = std::map<TileKey, maps::Tile>;

bool AllZero(const maps::Tile& tile) {
  return std::all_of(tile.begin(), tile.end(), [](double v) { return v == 0.0; });
}

// The tile index in columns `column` (ti) and `column` + 1 (tj) of a row.
geometry::TileIndex TileAt(const Statement& s, int column) {
  return {static_cast<int32_t>(s.ColumnInt(column)), static_cast<int32_t>(s.ColumnInt(column + 1))};
}

// delta = fresh - stored, per slot-layer tile.
TileDelta ContributionDelta(Database& db, const std::string& mission_id,
                            const maps::MissionContribution& fresh) {
  TileDelta delta;
  {
    Statement s = db.Prepare(
        "SELECT layer, slot, ti, tj, data FROM mission_tiles WHERE mission_id = ? AND slot >= 0");
    s.Bind(1, mission_id);
    maps::Tile old;
    while (s.Step()) {
      maps::DecodeTile(s.ColumnBlob(4), &old);
      maps::Tile& d =
          delta
              .try_emplace(TileKey{
                  static_cast<int>(s.ColumnInt(0)), static_cast<int>(s.ColumnInt(1)),
                  static_cast<int32_t>(s.ColumnInt(2)), static_cast<int32_t>(s.ColumnInt(3))})
              .first->second;
      for (int k = 0; k < geometry::kCellsPerTile; ++k) d[k] -= old[k];
    }
  }
  for (const auto& [key, layer] : fresh) {
    if (key.second == maps::kMissionOnlySlot) continue;
    for (const auto& [t, tile] : layer.tiles()) {
      maps::Tile& d =
          delta.try_emplace(TileKey{static_cast<int>(key.first), key.second, t.ti, t.tj})
              .first->second;
      for (int k = 0; k < geometry::kCellsPerTile; ++k) d[k] += tile[k];
    }
  }
  return delta;
}

// Moves the site's slot aggregates by `delta`.
LayerRepository::AggregatesMoved ApplyToSlotTiles(Database& db, const std::string& site_id,
                                                  const TileDelta& delta) {
  LayerRepository::AggregatesMoved moved;
  for (const auto& [key, d] : delta) {
    if (AllZero(d)) continue;
    const auto& [layer, slot, ti, tj] = key;
    moved.slots.insert(slot);
    moved.dirt = moved.dirt || layer == static_cast<int>(maps::StoredLayer::kDirtObserved) ||
                 layer == static_cast<int>(maps::StoredLayer::kDirtDirty);
    maps::Tile aggregate{};
    {
      Statement s = db.Prepare(
          "SELECT data FROM slot_tiles WHERE site_id = ? AND layer = ? AND slot = ? AND ti = ? "
          "AND tj = ?");
      s.Bind(1, site_id).Bind(2, layer).Bind(3, slot).Bind(4, ti).Bind(5, tj);
      if (s.Step()) maps::DecodeTile(s.ColumnBlob(0), &aggregate);
    }
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      aggregate[k] += d[k];
      // Removing a contribution can leave rounding residue where nothing remains: a cell
      // must not look observed because of 1e-17 s.
      if (std::abs(aggregate[k]) < 1e-9) aggregate[k] = 0.0;
    }
    db.Prepare(
          "INSERT INTO slot_tiles(site_id, layer, slot, ti, tj, data) VALUES(?, ?, ?, ?, ?, ?) "
          "ON CONFLICT(site_id, layer, slot, ti, tj) DO UPDATE SET data = excluded.data")
        .Bind(1, site_id)
        .Bind(2, layer)
        .Bind(3, slot)
        .Bind(4, ti)
        .Bind(5, tj)
        .BindBlob(6, maps::EncodeTile(aggregate))
        .Run();
  }
  return moved;
}

// Stores `fresh` as the mission's contribution; all-zero slot tiles are left out, as they add
// nothing to an aggregate.
void ReplaceMissionTiles(Database& db, const std::string& mission_id,
                         const maps::MissionContribution& fresh) {
  db.Prepare("DELETE FROM mission_tiles WHERE mission_id = ?").Bind(1, mission_id).Run();
  Statement insert = db.Prepare(
      "INSERT INTO mission_tiles(mission_id, layer, slot, ti, tj, data) VALUES(?, ?, ?, ?, ?, ?)");
  for (const auto& [key, layer] : fresh) {
    for (const auto& [t, tile] : layer.tiles()) {
      if (key.second != maps::kMissionOnlySlot && AllZero(tile)) continue;
      insert.Bind(1, mission_id).Bind(2, static_cast<int>(key.first)).Bind(3, key.second);
      insert.Bind(4, t.ti);
      insert.Bind(5, t.tj).BindBlob(6, maps::EncodeTile(tile)).Run();
      insert.Reset();
    }
  }
}

}  // namespace

LayerRepository::AggregatesMoved LayerRepository::StoreContribution(
    const std::string& site_id, const std::string& mission_id,
    const maps::MissionContribution& fresh) {
  const AggregatesMoved moved =
      ApplyToSlotTiles(db_, site_id, ContributionDelta(db_, mission_id, fresh));
  ReplaceMissionTiles(db_, mission_id, fresh);
  return moved;
}

maps::TiledLayer LayerRepository::ReadSlotLayer(const std::string& site_id, maps::StoredLayer layer,
                                                int slot) {
  maps::TiledLayer out(0.0);
  Statement s = db_.Prepare(
      "SELECT ti, tj, data FROM slot_tiles WHERE site_id = ? AND layer = ? AND slot = ?");
  s.Bind(1, site_id).Bind(2, static_cast<int>(layer)).Bind(3, slot);
  while (s.Step()) maps::DecodeTile(s.ColumnBlob(2), &out.MutableTile(TileAt(s, 0)));
  return out;
}

maps::TiledLayer LayerRepository::ReadMissionLayer(const std::string& mission_id,
                                                   maps::StoredLayer layer) {
  const bool state_layer = !maps::IsSlotLayer(layer);
  maps::TiledLayer out(state_layer ? kNaN : 0.0);
  Statement s =
      db_.Prepare("SELECT ti, tj, data FROM mission_tiles WHERE mission_id = ? AND layer = ?");
  s.Bind(1, mission_id).Bind(2, static_cast<int>(layer));
  maps::Tile tile;
  while (s.Step()) {
    maps::DecodeTile(s.ColumnBlob(2), &tile);
    maps::Tile& dst = out.MutableTile(TileAt(s, 0));
    if (state_layer) {
      dst = tile;  // one slot (-1) only
    } else {
      for (int k = 0; k < geometry::kCellsPerTile; ++k) dst[k] += tile[k];
    }
  }
  return out;
}

maps::MissionContribution LayerRepository::ReadMissionPresence(const std::string& mission_id) {
  maps::MissionContribution out;
  Statement s = db_.Prepare(
      "SELECT layer, slot, ti, tj, data FROM mission_tiles WHERE mission_id = ? AND slot >= 0 "
      "AND layer IN (?, ?)");
  s.Bind(1, mission_id).Bind(2, static_cast<int>(maps::StoredLayer::kObservedSeconds));
  s.Bind(3, static_cast<int>(maps::StoredLayer::kPersonSeconds));
  while (s.Step()) {
    const maps::ContributionKey key{static_cast<maps::StoredLayer>(s.ColumnInt(0)),
                                    static_cast<int>(s.ColumnInt(1))};
    maps::DecodeTile(s.ColumnBlob(4), &out[key].MutableTile(TileAt(s, 2)));
  }
  return out;
}

std::map<int, maps::TiledLayer> LayerRepository::ReadSlotLayers(const std::string& site_id,
                                                                maps::StoredLayer layer,
                                                                geometry::TileIndex min,
                                                                geometry::TileIndex max) {
  std::map<int, maps::TiledLayer> layers;
  Statement s = db_.Prepare(
      "SELECT slot, ti, tj, data FROM slot_tiles WHERE site_id = ? AND layer = ? "
      "AND ti BETWEEN ? AND ? AND tj BETWEEN ? AND ?");
  s.Bind(1, site_id).Bind(2, static_cast<int>(layer)).Bind(3, min.ti).Bind(4, max.ti);
  s.Bind(5, min.tj).Bind(6, max.tj);
  while (s.Step()) {
    maps::TiledLayer& out = layers[static_cast<int>(s.ColumnInt(0))];
    maps::DecodeTile(s.ColumnBlob(3), &out.MutableTile(TileAt(s, 1)));
  }
  return layers;
}

std::map<std::pair<std::string, int>, maps::TiledLayer> LayerRepository::ReadMissionSlotLayers(
    const std::string& site_id, maps::StoredLayer layer, geometry::TileIndex min,
    geometry::TileIndex max) {
  std::map<std::pair<std::string, int>, maps::TiledLayer> layers;
  Statement s = db_.Prepare(
      "SELECT t.mission_id, t.slot, t.ti, t.tj, t.data FROM mission_tiles t "
      "JOIN missions m ON m.id = t.mission_id WHERE m.site_id = ? AND t.layer = ? "
      "AND t.slot >= 0 AND t.ti BETWEEN ? AND ? AND t.tj BETWEEN ? AND ?");
  s.Bind(1, site_id).Bind(2, static_cast<int>(layer)).Bind(3, min.ti).Bind(4, max.ti);
  s.Bind(5, min.tj).Bind(6, max.tj);
  while (s.Step()) {
    maps::TiledLayer& out = layers[{s.ColumnText(0), static_cast<int>(s.ColumnInt(1))}];
    maps::DecodeTile(s.ColumnBlob(4), &out.MutableTile(TileAt(s, 2)));
  }
  return layers;
}

}  // namespace cleanmap::mapstore

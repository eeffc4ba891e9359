// MapStore: the site's static map.
#include <chrono>

#include "common/errors.h"
#include "mapstore/map_store.h"
#include "mapstore/sqlite_db.h"

namespace cleanmap::mapstore {
namespace {}  // namespace

void MapStore::PutStaticMap(const std::string& site_id, const maps::StaticMap& map) {
  ValidateStaticMap(map);
  std::lock_guard lock(mutex_);
  Transaction tx(*db_);
  PutStaticMapLocked(site_id, map);
  Commit(tx);
}

void MapStore::ValidateStaticMap(const maps::StaticMap& map) {
  if (map.width < 0 || map.height < 0 ||
      map.cells.size() != static_cast<size_t>(map.width) * static_cast<size_t>(map.height)) {
    throw InvalidInput("a static map needs width x height cells");
  }
}

void MapStore::PutStaticMapLocked(const std::string& site_id, const maps::StaticMap& map) {
  GetSiteLocked(site_id);
  const std::string cells(reinterpret_cast<const char*>(map.cells.data()), map.cells.size());
  db_->Prepare(
         "INSERT OR REPLACE INTO static_maps(site_id, cell_size, i0, j0, width, height, cells, "
         "octree, updated_at) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?)")
      .Bind(1, site_id)
      .Bind(2, map.cell_size)
      .Bind(3, map.i0)
      .Bind(4, map.j0)
      .Bind(5, map.width)
      .Bind(6, map.height)
      .BindBlob(7, cells)
      .BindBlob(8, map.octree)
      .Bind(9, config_.clock->Now())
      .Run();
  BumpDataVersion(site_id);
}

std::optional<maps::StaticMap> MapStore::GetStaticMap(const std::string& site_id) {
  std::lock_guard lock(mutex_);
  return GetStaticMapLocked(site_id);
}

std::optional<maps::StaticMap> MapStore::GetStaticMapLocked(const std::string& site_id) {
  Statement s = db_->Prepare(
      "SELECT cell_size, i0, j0, width, height, cells, octree FROM static_maps WHERE site_id = ?");
  s.Bind(1, site_id);
  if (!s.Step()) return std::nullopt;
  maps::StaticMap map;
  map.cell_size = s.ColumnDouble(0);
  map.i0 = static_cast<int32_t>(s.ColumnInt(1));
  map.j0 = static_cast<int32_t>(s.ColumnInt(2));
  map.width = static_cast<int32_t>(s.ColumnInt(3));
  map.height = static_cast<int32_t>(s.ColumnInt(4));
  const std::string_view cells = s.ColumnBlob(5);
  map.cells.assign(cells.begin(), cells.end());
  map.octree = std::string(s.ColumnBlob(6));
  return map;
}

}  // namespace cleanmap::mapstore

#include "mapstore/static_map_repository.h"

#include <cstdint>
#include <string_view>

#include "common/errors.h"
#include "mapstore/database.h"

namespace cleanmap::mapstore {

void ValidateStaticMap(const maps::StaticMap& map) {
  if (map.width < 0 || map.height < 0 ||
      map.cells.size() != static_cast<size_t>(map.width) * static_cast<size_t>(map.height)) {
    throw InvalidInput("a static map needs width x height cells");
  }
  if (map.column_counts.size() % maps::kColumnCountBytes != 0) {
    throw InvalidInput("a static map's column counts must be whole 16-byte records");
  }
}

void StaticMapRepository::Put(const std::string& site_id, const maps::StaticMap& map) {
  const std::string cells(reinterpret_cast<const char*>(map.cells.data()), map.cells.size());
  db_.Prepare(
         "INSERT INTO static_maps(site_id, cell_size, i0, j0, width, height, cells, octree, "
         "column_counts, updated_at) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT(site_id) "
         "DO UPDATE SET cell_size = excluded.cell_size, i0 = excluded.i0, j0 = excluded.j0, "
         "width = excluded.width, height = excluded.height, cells = excluded.cells, "
         "octree = excluded.octree, column_counts = excluded.column_counts, "
         "updated_at = excluded.updated_at")
      .Bind(1, site_id)
      .Bind(2, map.cell_size)
      .Bind(3, map.i0)
      .Bind(4, map.j0)
      .Bind(5, map.width)
      .Bind(6, map.height)
      .BindBlob(7, cells)
      .BindBlob(8, map.octree)
      .BindBlob(9, map.column_counts)
      .Bind(10, clock_.Now())
      .Run();
}

std::optional<maps::StaticMap> StaticMapRepository::Find(const std::string& site_id) {
  Statement s = db_.Prepare(
      "SELECT cell_size, i0, j0, width, height, cells, octree, column_counts FROM static_maps "
      "WHERE site_id = ?");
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
  map.column_counts = std::string(s.ColumnBlob(7));
  return map;
}

}  // namespace cleanmap::mapstore

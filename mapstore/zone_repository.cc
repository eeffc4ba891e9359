#include "mapstore/zone_repository.h"

#include <cstring>
#include <string_view>

#include "common/errors.h"
#include "maps/zone_cells.h"
#include "mapstore/database.h"
#include "mapstore/limits.h"
#include "mapstore/store_util.h"

namespace cleanmap::mapstore {
namespace {

std::string PackPolygon(const std::vector<geometry::Position>& polygon) {
  std::string blob(polygon.size() * 2 * sizeof(double), '\0');
  for (size_t k = 0; k < polygon.size(); ++k) {
    const double v[2] = {polygon[k].x, polygon[k].y};
    std::memcpy(blob.data() + k * sizeof v, v, sizeof v);
  }
  return blob;
}

std::vector<geometry::Position> UnpackPolygon(std::string_view blob) {
  std::vector<geometry::Position> polygon(blob.size() / (2 * sizeof(double)));
  for (size_t k = 0; k < polygon.size(); ++k) {
    double v[2];
    std::memcpy(v, blob.data() + k * sizeof v, sizeof v);
    polygon[k] = {v[0], v[1]};
  }
  return polygon;
}

}  // namespace

void ValidateZone(const maps::Zone& zone) {
  // A zone's name is a segment of its URL, and ?zones= lists names with commas.
  if (!ValidName(zone.name, 128, "/,")) {
    throw InvalidInput(
        "zone name must be 1..128 characters, without '/', ',' or control characters");
  }
  if (zone.polygon.size() < 3 || zone.polygon.size() > maps::kMaxZoneVertices) {
    throw InvalidInput("zone '" + zone.name + "' needs 3 to " +
                       std::to_string(maps::kMaxZoneVertices) + " vertices, got " +
                       std::to_string(zone.polygon.size()));
  }
  double twice_area = 0.0;
  for (size_t k = 0; k < zone.polygon.size(); ++k) {
    const geometry::Position& a = zone.polygon[k];
    const geometry::Position& b = zone.polygon[(k + 1) % zone.polygon.size()];
    if (!ValidCoordinate(a.x) || !ValidCoordinate(a.y)) {
      throw InvalidInput("zone '" + zone.name + "' vertex " + std::to_string(k) +
                         " must be finite and within " + std::to_string(int(kMaxCoordinate)) +
                         " m of the map origin");
    }
    twice_area += a.x * b.y - b.x * a.y;
  }
  if (twice_area == 0.0) throw InvalidInput("zone '" + zone.name + "' has zero area");
}

void ZoneRepository::Put(const std::string& site_id, const maps::Zone& zone) {
  db_.Prepare(
         "INSERT INTO zones(site_id, name, polygon) VALUES(?, ?, ?) ON CONFLICT(site_id, name) "
         "DO UPDATE SET polygon = excluded.polygon")
      .Bind(1, site_id)
      .Bind(2, zone.name)
      .BindBlob(3, PackPolygon(zone.polygon))
      .Run();
}

std::vector<maps::Zone> ZoneRepository::List(const std::string& site_id) {
  std::vector<maps::Zone> zones;
  Statement s = db_.Prepare("SELECT name, polygon FROM zones WHERE site_id = ? ORDER BY name");
  s.Bind(1, site_id);
  while (s.Step()) zones.push_back({s.ColumnText(0), UnpackPolygon(s.ColumnBlob(1))});
  return zones;
}

bool ZoneRepository::Delete(const std::string& site_id, const std::string& name) {
  db_.Prepare("DELETE FROM zones WHERE site_id = ? AND name = ?")
      .Bind(1, site_id)
      .Bind(2, name)
      .Run();
  return db_.Changes() > 0;
}

}  // namespace cleanmap::mapstore

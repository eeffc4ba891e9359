#include "mapstore/schema.h"

#include <array>
#include <string>

#include "mapstore/errors.h"
#include "mapstore/sqlite_db.h"

namespace cleanmap::mapstore {
namespace {

// Index k holds the step from user_version k to k + 1. Never edit a released step: add one.
constexpr std::array<const char*, kSchemaVersion> kMigrations = {
    // 0 -> 1: sites, missions, raw mission data, tiled layers, zones.
    R"sql(
CREATE TABLE sites(
  id TEXT PRIMARY KEY,
  name TEXT NOT NULL,
  timezone TEXT NOT NULL,
  cell_size REAL NOT NULL,
  slot_minutes INTEGER NOT NULL,
  created_at REAL NOT NULL
);
CREATE TABLE missions(
  id TEXT PRIMARY KEY,
  site_id TEXT NOT NULL REFERENCES sites(id),
  robot TEXT NOT NULL DEFAULT '',
  start_t REAL,
  end_t REAL,
  ended INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX missions_by_site ON missions(site_id, start_t);
CREATE TABLE poses(
  mission_id TEXT NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  t REAL NOT NULL, x REAL NOT NULL, y REAL NOT NULL, yaw REAL NOT NULL,
  PRIMARY KEY(mission_id, t)
) WITHOUT ROWID;
-- One row per trajectory; points are packed little-endian float64 (t, x, y), sorted by t.
CREATE TABLE tracks(
  mission_id TEXT NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  track_id TEXT NOT NULL,
  point_count INTEGER NOT NULL,
  t_begin REAL NOT NULL,
  t_end REAL NOT NULL,
  points BLOB NOT NULL,
  PRIMARY KEY(mission_id, track_id)
) WITHOUT ROWID;
CREATE TABLE dirt_observations(
  mission_id TEXT NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  t REAL NOT NULL, x REAL NOT NULL, y REAL NOT NULL,
  score REAL NOT NULL, dirty INTEGER NOT NULL,
  PRIMARY KEY(mission_id, t, x, y)
) WITHOUT ROWID;
-- A mission's contribution to each slot layer (slot -1: mission-only layers).
CREATE TABLE mission_tiles(
  mission_id TEXT NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  layer INTEGER NOT NULL, slot INTEGER NOT NULL, ti INTEGER NOT NULL, tj INTEGER NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY(mission_id, layer, slot, ti, tj)
) WITHOUT ROWID;
-- The sum over the site's missions of mission_tiles, per slot.
CREATE TABLE slot_tiles(
  site_id TEXT NOT NULL REFERENCES sites(id),
  layer INTEGER NOT NULL, slot INTEGER NOT NULL, ti INTEGER NOT NULL, tj INTEGER NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY(site_id, layer, slot, ti, tj)
) WITHOUT ROWID;
-- Polygon vertices packed little-endian float64 (x, y).
CREATE TABLE zones(
  site_id TEXT NOT NULL REFERENCES sites(id),
  name TEXT NOT NULL,
  polygon BLOB NOT NULL,
  PRIMARY KEY(site_id, name)
) WITHOUT ROWID;
)sql",
};

}  // namespace

void MigrateSchema(SqliteDb& db) {
  const int version = db.UserVersion();
  if (version > kSchemaVersion) {
    throw StorageError("database '" + db.path() + "' has schema version " +
                       std::to_string(version) + ", newer than this cleanmap (" +
                       std::to_string(kSchemaVersion) + "); upgrade cleanmap");
  }
  for (int v = version; v < kSchemaVersion; ++v) {
    Transaction tx(db);
    db.Exec(kMigrations[v]);
    db.SetUserVersion(v + 1);
    tx.Commit();
  }
}

}  // namespace cleanmap::mapstore

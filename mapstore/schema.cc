#include "mapstore/schema.h"

#include <array>
#include <string>

#include "common/errors.h"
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
-- Raw samples are stored in chunks of packed little-endian float64 records (record_blob.h),
-- sorted by t: poses (t, x, y, yaw), dirt observations (t, x, y, score, dirty). The key includes a
-- 64-bit FNV-1a digest of the data: a chunk sent twice is stored once, a different chunk that
-- happens to share times and count is kept; samples repeated across chunks are dropped on read.
CREATE TABLE pose_chunks(
  mission_id TEXT NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  first_t REAL NOT NULL, last_t REAL NOT NULL, count INTEGER NOT NULL,
  digest INTEGER NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY(mission_id, first_t, last_t, count, digest)
) WITHOUT ROWID;
-- One row per trajectory; points are packed records (t, x, y), sorted by t, unique t.
CREATE TABLE tracks(
  mission_id TEXT NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  track_id TEXT NOT NULL,
  point_count INTEGER NOT NULL,
  t_begin REAL NOT NULL,
  t_end REAL NOT NULL,
  points BLOB NOT NULL,
  PRIMARY KEY(mission_id, track_id)
) WITHOUT ROWID;
CREATE TABLE dirt_chunks(
  mission_id TEXT NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  first_t REAL NOT NULL, last_t REAL NOT NULL, count INTEGER NOT NULL,
  digest INTEGER NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY(mission_id, first_t, last_t, count, digest)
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
    // 1 -> 2: a per-site data version (bumped by every change that alters what the site's layers
    // and zones answer, for ETags and caches) and API tokens (only a SHA-256 of each is kept).
    R"sql(
ALTER TABLE sites ADD COLUMN data_version INTEGER NOT NULL DEFAULT 0;
CREATE TABLE tokens(
  name TEXT PRIMARY KEY,
  role TEXT NOT NULL CHECK(role IN ('robot', 'operator', 'viewer')),
  hash BLOB NOT NULL UNIQUE,
  created_at REAL NOT NULL,
  revoked_at REAL
) WITHOUT ROWID;
)sql",
    // 2 -> 3: people detections per mission and detector, in the map frame, packed records
    // (t, x, y, z, probability) like poses; the tracker turns them into trajectories.
    R"sql(
CREATE TABLE detection_chunks(
  mission_id TEXT NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  detector TEXT NOT NULL,
  first_t REAL NOT NULL, last_t REAL NOT NULL, count INTEGER NOT NULL,
  digest INTEGER NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY(mission_id, detector, first_t, last_t, count, digest)
) WITHOUT ROWID;
)sql",
    // 3 -> 4: detections keep the sensor pose of range/bearing detectors (8 fields per record;
    // rows written before keep their 5), and trained classifiers are stored, versioned, with at
    // most one active per kind.
    R"sql(
ALTER TABLE detection_chunks ADD COLUMN record_fields INTEGER NOT NULL DEFAULT 5;
CREATE TABLE models(
  kind TEXT NOT NULL,
  version INTEGER NOT NULL,
  created_at REAL NOT NULL,
  model BLOB NOT NULL,
  range BLOB NOT NULL,
  metadata TEXT NOT NULL,
  active INTEGER NOT NULL DEFAULT 0,
  PRIMARY KEY(kind, version)
) WITHOUT ROWID;
CREATE UNIQUE INDEX models_one_active ON models(kind) WHERE active = 1;
)sql",
    // 4 -> 5: objects the floor camera saw on the floor, per mission, packed records
    // (t, x, y, width, length, height).
    R"sql(
CREATE TABLE floor_object_chunks(
  mission_id TEXT NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  first_t REAL NOT NULL, last_t REAL NOT NULL, count INTEGER NOT NULL,
  digest INTEGER NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY(mission_id, first_t, last_t, count, digest)
) WITHOUT ROWID;
)sql",
    // 5 -> 6: the site's static map: the OctoMap (.bt) and its 2D projection (int8 cells,
    // -1 unknown, 0 free, 100 occupied, rows from j0 upwards).
    R"sql(
CREATE TABLE static_maps(
  site_id TEXT PRIMARY KEY REFERENCES sites(id),
  cell_size REAL NOT NULL,
  i0 INTEGER NOT NULL, j0 INTEGER NOT NULL, width INTEGER NOT NULL, height INTEGER NOT NULL,
  cells BLOB NOT NULL,
  octree BLOB NOT NULL,
  updated_at REAL NOT NULL
) WITHOUT ROWID;
)sql",
    // 6 -> 7: dirt observations carry how many pixels the frame judged (6 fields per record; rows
    // written before keep their 5, one vote each in the dirt filter).
    R"sql(
ALTER TABLE dirt_chunks ADD COLUMN record_fields INTEGER NOT NULL DEFAULT 5;
)sql",
    // 7 -> 8: token scopes: the robot a robot token acts for, and the sites (one id a line) a
    // token may touch. NULL: any, as every token before this step.
    R"sql(
ALTER TABLE tokens ADD COLUMN robot TEXT;
ALTER TABLE tokens ADD COLUMN sites TEXT;
)sql",
    // 8 -> 9: feed tokens (one site's calendar feed, api/schedule_routes.cc). A CHECK constraint
    // cannot be altered in SQLite: the table is rebuilt with the new role list, rows kept.
    R"sql(
CREATE TABLE tokens_v9(
  name TEXT PRIMARY KEY,
  role TEXT NOT NULL CHECK(role IN ('robot', 'operator', 'viewer', 'feed')),
  hash BLOB NOT NULL UNIQUE,
  created_at REAL NOT NULL,
  revoked_at REAL,
  robot TEXT,
  sites TEXT
) WITHOUT ROWID;
INSERT INTO tokens_v9(name, role, hash, created_at, revoked_at, robot, sites)
  SELECT name, role, hash, created_at, revoked_at, robot, sites FROM tokens;
DROP TABLE tokens;
ALTER TABLE tokens_v9 RENAME TO tokens;
)sql",
    // 9 -> 10: a site's opening hours, as the lines of maps/weekly_hours.h joined by newlines;
    // NULL while not known.
    R"sql(
ALTER TABLE sites ADD COLUMN opening_hours TEXT;
)sql",
    // 10 -> 11: the static map's per-column counts of voxels seen occupied and seen free
    // (maps::StaticMap::column_counts); empty for maps stored before, whose columns then count
    // as never observed.
    R"sql(
ALTER TABLE static_maps ADD COLUMN column_counts BLOB NOT NULL DEFAULT x'';
)sql",
    // 11 -> 12: per zone, mission and slot, the zone's share of the mission's presence layers
    // (maps/zone_presence.h), written with the mission's layers, so that planning reads these
    // and not every mission's tiles. The sites stored before are filled once, when a store
    // opens the file for writing (zone_sums_pending).
    R"sql(
CREATE TABLE zone_mission_sums(
  mission_id TEXT NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  zone TEXT NOT NULL,
  slot INTEGER NOT NULL,
  observed_cells INTEGER NOT NULL,
  observed_seconds REAL NOT NULL,
  presence REAL NOT NULL,
  PRIMARY KEY(mission_id, zone, slot)
) WITHOUT ROWID;
CREATE TABLE zone_sums_pending(site_id TEXT PRIMARY KEY) WITHOUT ROWID;
INSERT INTO zone_sums_pending(site_id) SELECT id FROM sites;
)sql",
    // 12 -> 13: each row's sample time; per zone the sums its presence models are fitted from
    // (maps/presence_moments.h), kept up to date with the rows; and per zone and slot its share
    // of the slot aggregates (maps::ZoneSlotSums; slot -1: dirt over the whole week), kept up to
    // date with them. Every site is filled again once, at the first writable open.
    R"sql(
ALTER TABLE zone_mission_sums ADD COLUMN t REAL NOT NULL DEFAULT 0;
CREATE TABLE zone_moments(
  site_id TEXT NOT NULL REFERENCES sites(id) ON DELETE CASCADE,
  zone TEXT NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY(site_id, zone)
) WITHOUT ROWID;
CREATE TABLE zone_slot_sums(
  site_id TEXT NOT NULL REFERENCES sites(id) ON DELETE CASCADE,
  zone TEXT NOT NULL,
  slot INTEGER NOT NULL,
  observed_cells INTEGER NOT NULL,
  observed_seconds REAL NOT NULL,
  presence REAL NOT NULL,
  dirt_observed_cells INTEGER NOT NULL,
  dirt_frequency REAL NOT NULL,
  PRIMARY KEY(site_id, zone, slot)
) WITHOUT ROWID;
INSERT OR IGNORE INTO zone_sums_pending(site_id) SELECT id FROM sites;
)sql",
    // 13 -> 14: when a mission's trajectories and detections were deleted after the retention
    // time (NULL: kept).
    R"sql(
ALTER TABLE missions ADD COLUMN raw_deleted_at REAL;
)sql",
    // 14 -> 15: the floor-camera images a site opts in to keeping (maps::Site::floor_image_days,
    // 0: none), as the robot sent them, one row per mission and frame time.
    R"sql(
ALTER TABLE sites ADD COLUMN floor_image_days INTEGER NOT NULL DEFAULT 0;
CREATE TABLE floor_images(
  id INTEGER PRIMARY KEY,
  mission_id TEXT NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  t REAL NOT NULL, x REAL NOT NULL, y REAL NOT NULL, yaw REAL NOT NULL,
  color_png BLOB NOT NULL,
  depth_png BLOB NOT NULL,
  UNIQUE(mission_id, t)
);
CREATE INDEX floor_images_by_t ON floor_images(t);
)sql",
};

}  // namespace

void MigrateSchema(SqliteDb& db, int target_version) {
  const int version = db.UserVersion();
  if (version > kSchemaVersion) {
    throw StorageError("database '" + db.path() + "' has schema version " +
                       std::to_string(version) + ", newer than this cleanmap (" +
                       std::to_string(kSchemaVersion) + "); upgrade cleanmap");
  }
  for (int v = version; v < target_version; ++v) {
    Transaction tx(db);
    db.Exec(kMigrations[v]);
    db.SetUserVersion(v + 1);
    tx.Commit();
  }
}

}  // namespace cleanmap::mapstore

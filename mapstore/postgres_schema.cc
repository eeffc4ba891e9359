// The PostgreSQL schema: SQLite's version 13 (schema.cc) with PostgreSQL's types. Every text
// column compares bytewise (COLLATE "C"), as SQLite's do, so listings sort the same on both
// whatever the cluster's locale.
#include "common/errors.h"
#include "mapstore/postgres_db.h"
#include "mapstore/schema.h"

namespace cleanmap::mapstore {
namespace {

constexpr const char* kSchema13 = R"sql(
CREATE TABLE sites(
  id TEXT COLLATE "C" PRIMARY KEY,
  name TEXT COLLATE "C" NOT NULL,
  timezone TEXT COLLATE "C" NOT NULL,
  cell_size DOUBLE PRECISION NOT NULL,
  slot_minutes BIGINT NOT NULL,
  created_at DOUBLE PRECISION NOT NULL,
  data_version BIGINT NOT NULL DEFAULT 0,
  opening_hours TEXT COLLATE "C"
);
CREATE TABLE missions(
  id TEXT COLLATE "C" PRIMARY KEY,
  site_id TEXT COLLATE "C" NOT NULL REFERENCES sites(id),
  robot TEXT COLLATE "C" NOT NULL DEFAULT '',
  start_t DOUBLE PRECISION,
  end_t DOUBLE PRECISION,
  ended BIGINT NOT NULL DEFAULT 0
);
CREATE INDEX missions_by_site ON missions(site_id, start_t);
CREATE TABLE pose_chunks(
  mission_id TEXT COLLATE "C" NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  first_t DOUBLE PRECISION NOT NULL, last_t DOUBLE PRECISION NOT NULL, count BIGINT NOT NULL,
  digest BIGINT NOT NULL,
  data BYTEA NOT NULL,
  PRIMARY KEY(mission_id, first_t, last_t, count, digest)
);
CREATE TABLE tracks(
  mission_id TEXT COLLATE "C" NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  track_id TEXT COLLATE "C" NOT NULL,
  point_count BIGINT NOT NULL,
  t_begin DOUBLE PRECISION NOT NULL,
  t_end DOUBLE PRECISION NOT NULL,
  points BYTEA NOT NULL,
  PRIMARY KEY(mission_id, track_id)
);
CREATE TABLE dirt_chunks(
  mission_id TEXT COLLATE "C" NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  first_t DOUBLE PRECISION NOT NULL, last_t DOUBLE PRECISION NOT NULL, count BIGINT NOT NULL,
  digest BIGINT NOT NULL,
  data BYTEA NOT NULL,
  record_fields BIGINT NOT NULL DEFAULT 5,
  PRIMARY KEY(mission_id, first_t, last_t, count, digest)
);
CREATE TABLE detection_chunks(
  mission_id TEXT COLLATE "C" NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  detector TEXT COLLATE "C" NOT NULL,
  first_t DOUBLE PRECISION NOT NULL, last_t DOUBLE PRECISION NOT NULL, count BIGINT NOT NULL,
  digest BIGINT NOT NULL,
  data BYTEA NOT NULL,
  record_fields BIGINT NOT NULL DEFAULT 5,
  PRIMARY KEY(mission_id, detector, first_t, last_t, count, digest)
);
CREATE TABLE floor_object_chunks(
  mission_id TEXT COLLATE "C" NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  first_t DOUBLE PRECISION NOT NULL, last_t DOUBLE PRECISION NOT NULL, count BIGINT NOT NULL,
  digest BIGINT NOT NULL,
  data BYTEA NOT NULL,
  PRIMARY KEY(mission_id, first_t, last_t, count, digest)
);
CREATE TABLE mission_tiles(
  mission_id TEXT COLLATE "C" NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  layer BIGINT NOT NULL, slot BIGINT NOT NULL, ti BIGINT NOT NULL, tj BIGINT NOT NULL,
  data BYTEA NOT NULL,
  PRIMARY KEY(mission_id, layer, slot, ti, tj)
);
CREATE TABLE slot_tiles(
  site_id TEXT COLLATE "C" NOT NULL REFERENCES sites(id),
  layer BIGINT NOT NULL, slot BIGINT NOT NULL, ti BIGINT NOT NULL, tj BIGINT NOT NULL,
  data BYTEA NOT NULL,
  PRIMARY KEY(site_id, layer, slot, ti, tj)
);
CREATE TABLE zones(
  site_id TEXT COLLATE "C" NOT NULL REFERENCES sites(id),
  name TEXT COLLATE "C" NOT NULL,
  polygon BYTEA NOT NULL,
  PRIMARY KEY(site_id, name)
);
CREATE TABLE tokens(
  name TEXT COLLATE "C" PRIMARY KEY,
  role TEXT COLLATE "C" NOT NULL CHECK(role IN ('robot', 'operator', 'viewer', 'feed')),
  hash BYTEA NOT NULL UNIQUE,
  created_at DOUBLE PRECISION NOT NULL,
  revoked_at DOUBLE PRECISION,
  robot TEXT COLLATE "C",
  sites TEXT COLLATE "C"
);
CREATE TABLE models(
  kind TEXT COLLATE "C" NOT NULL,
  version BIGINT NOT NULL,
  created_at DOUBLE PRECISION NOT NULL,
  model BYTEA NOT NULL,
  range BYTEA NOT NULL,
  metadata TEXT COLLATE "C" NOT NULL,
  active BIGINT NOT NULL DEFAULT 0,
  PRIMARY KEY(kind, version)
);
CREATE UNIQUE INDEX models_one_active ON models(kind) WHERE active = 1;
CREATE TABLE static_maps(
  site_id TEXT COLLATE "C" PRIMARY KEY REFERENCES sites(id),
  cell_size DOUBLE PRECISION NOT NULL,
  i0 BIGINT NOT NULL, j0 BIGINT NOT NULL, width BIGINT NOT NULL, height BIGINT NOT NULL,
  cells BYTEA NOT NULL,
  octree BYTEA NOT NULL,
  updated_at DOUBLE PRECISION NOT NULL,
  column_counts BYTEA NOT NULL DEFAULT ''::bytea
);
CREATE TABLE zone_mission_sums(
  mission_id TEXT COLLATE "C" NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  zone TEXT COLLATE "C" NOT NULL,
  slot BIGINT NOT NULL,
  observed_cells BIGINT NOT NULL,
  observed_seconds DOUBLE PRECISION NOT NULL,
  presence DOUBLE PRECISION NOT NULL,
  t DOUBLE PRECISION NOT NULL DEFAULT 0,
  PRIMARY KEY(mission_id, zone, slot)
);
CREATE TABLE zone_sums_pending(site_id TEXT COLLATE "C" PRIMARY KEY);
CREATE TABLE zone_moments(
  site_id TEXT COLLATE "C" NOT NULL REFERENCES sites(id) ON DELETE CASCADE,
  zone TEXT COLLATE "C" NOT NULL,
  data BYTEA NOT NULL,
  PRIMARY KEY(site_id, zone)
);
CREATE TABLE zone_slot_sums(
  site_id TEXT COLLATE "C" NOT NULL REFERENCES sites(id) ON DELETE CASCADE,
  zone TEXT COLLATE "C" NOT NULL,
  slot BIGINT NOT NULL,
  observed_cells BIGINT NOT NULL,
  observed_seconds DOUBLE PRECISION NOT NULL,
  presence DOUBLE PRECISION NOT NULL,
  dirt_observed_cells BIGINT NOT NULL,
  dirt_frequency DOUBLE PRECISION NOT NULL,
  PRIMARY KEY(site_id, zone, slot)
);
)sql";

constexpr const char* kStep15 = R"sql(
ALTER TABLE sites ADD COLUMN floor_image_days BIGINT NOT NULL DEFAULT 0;
CREATE TABLE floor_images(
  id BIGSERIAL PRIMARY KEY,
  mission_id TEXT COLLATE "C" NOT NULL REFERENCES missions(id) ON DELETE CASCADE,
  t DOUBLE PRECISION NOT NULL, x DOUBLE PRECISION NOT NULL, y DOUBLE PRECISION NOT NULL,
  yaw DOUBLE PRECISION NOT NULL,
  color_png BYTEA NOT NULL,
  depth_png BYTEA NOT NULL,
  UNIQUE(mission_id, t)
);
CREATE INDEX floor_images_by_t ON floor_images(t);
)sql";

}  // namespace

int SchemaVersion(PostgresDb& db) {
  Statement exists = db.Prepare("SELECT to_regclass('cleanmap_schema') IS NOT NULL");
  if (!exists.Step() || exists.ColumnText(0) != "t") return 0;
  Statement version = db.Prepare("SELECT max(version) FROM cleanmap_schema");
  return version.Step() ? static_cast<int>(version.ColumnInt(0)) : 0;
}

void MigrateSchema(PostgresDb& db) {
  Transaction tx(db);  // the writers' lock: a second server waits here, then finds the schema
  const int version = SchemaVersion(db);
  if (version == 0) {
    db.Exec(kSchema13);
    db.Exec("CREATE TABLE cleanmap_schema(version INTEGER NOT NULL)");
    db.Exec("INSERT INTO cleanmap_schema(version) VALUES(13)");
  }
  if (version > kSchemaVersion) {
    throw StorageError("database '" + db.name() + "' has schema version " +
                       std::to_string(version) + "; this cleanmap reads version " +
                       std::to_string(kSchemaVersion));
  }
  // The steps after 13, as SQLite's (schema.cc).
  if (version <= 13) {
    db.Exec("ALTER TABLE missions ADD COLUMN raw_deleted_at DOUBLE PRECISION");
  }
  if (version <= 14) db.Exec(kStep15);
  db.Exec("UPDATE cleanmap_schema SET version = " + std::to_string(kSchemaVersion));
  tx.Commit();
}

}  // namespace cleanmap::mapstore

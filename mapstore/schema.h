// The versioned schema. On SQLite each migration moves PRAGMA user_version up by one; opening a
// file applies what is missing, in one transaction per step, and refuses files from a newer
// cleanmap. On PostgreSQL (whose stores began at version 13) the current schema is created whole
// in an empty database and its version kept in table cleanmap_schema; a later version adds its
// steps there the same way.
#pragma once

namespace cleanmap::mapstore {

class SqliteDb;
class PostgresDb;

inline constexpr int kSchemaVersion = 15;

// Throws StorageError if the file's schema is newer than kSchemaVersion or a migration fails.
// target_version < kSchemaVersion is for tests that need an old file.
void MigrateSchema(SqliteDb& db, int target_version = kSchemaVersion);

// Creates the schema in a database without one; several processes may race to: one creates it,
// the others find it. Throws StorageError for a schema of another version.
void MigrateSchema(PostgresDb& db);
// The stored schema version; 0 for a database without cleanmap's tables.
int SchemaVersion(PostgresDb& db);

}  // namespace cleanmap::mapstore

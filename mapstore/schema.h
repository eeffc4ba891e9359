// The versioned SQLite schema. Each migration moves PRAGMA user_version up by one; opening a file
// applies what is missing, in one transaction per step, and refuses files from a newer cleanmap.
#pragma once

namespace cleanmap::mapstore {

class SqliteDb;

inline constexpr int kSchemaVersion = 13;

// Throws StorageError if the file's schema is newer than kSchemaVersion or a migration fails.
// target_version < kSchemaVersion is for tests that need an old file.
void MigrateSchema(SqliteDb& db, int target_version = kSchemaVersion);

}  // namespace cleanmap::mapstore

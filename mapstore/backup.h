// Online backup and restore of a cleanmap database file with SQLite's backup API.
//
// BackupDatabase is safe while a server writes to the source: it reads through its own read-only
// connection (WAL readers never block the writer, nor the writer them) and copies a consistent
// snapshot; if a write lands meanwhile the copy restarts from that snapshot. The copy is written
// beside the destination, checked (PRAGMA integrity_check, schema version) and fsynced, then
// renamed over it: a destination either holds a whole checked backup or is left as it was.
#pragma once

#include <string>

namespace cleanmap::mapstore {

struct BackupReport {
  int64_t pages = 0;
  int64_t bytes = 0;
  int schema_version = 0;
};

// Throws StorageError if the source cannot be read or the copy fails its checks.
BackupReport BackupDatabase(const std::string& source, const std::string& destination);

// Replaces `database` by the checked contents of `backup`. Stop the server first: a running one
// keeps its own view of the file. Throws StorageError if the backup is not a valid cleanmap
// database of a schema this build reads.
BackupReport RestoreDatabase(const std::string& backup, const std::string& database);

}  // namespace cleanmap::mapstore

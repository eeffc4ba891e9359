#include "mapstore/backup.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "common/errors.h"
#include "mapstore/map_store.h"
#include "mapstore/schema.h"
#include "mapstore/sqlite_db.h"

namespace cleanmap::mapstore {
namespace {

struct CloseDb {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
using DbHandle = std::unique_ptr<sqlite3, CloseDb>;

DbHandle Open(const std::string& path, int flags, const char* what) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  DbHandle db(raw);
  CheckSqlite(db.get(), rc, std::string("opening ") + what + " '" + path + "'");
  sqlite3_busy_timeout(db.get(), 5000);
  return db;
}

std::string ScalarText(sqlite3* db, const char* sql) {
  sqlite3_stmt* s = nullptr;
  CheckSqlite(db, sqlite3_prepare_v2(db, sql, -1, &s, nullptr), sql);
  std::string out;
  int rc = sqlite3_step(s);
  while (rc == SQLITE_ROW) {
    if (!out.empty()) out += "\n";
    const unsigned char* text = sqlite3_column_text(s, 0);
    out += text ? reinterpret_cast<const char*>(text) : "";
    rc = sqlite3_step(s);
  }
  sqlite3_finalize(s);
  CheckSqlite(db, rc, sql);
  return out;
}

// Copies every page of `from` into `to` in steps, so a busy source is not held for long.
int64_t CopyPages(sqlite3* from, sqlite3* to, const std::string& what) {
  sqlite3_backup* backup = sqlite3_backup_init(to, "main", from, "main");
  if (backup == nullptr) CheckSqlite(to, sqlite3_errcode(to), what);
  int rc = SQLITE_OK;
  while (rc == SQLITE_OK || rc == SQLITE_BUSY || rc == SQLITE_LOCKED) {
    rc = sqlite3_backup_step(backup, 256);
    if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED) sqlite3_sleep(20);
  }
  const int64_t pages = sqlite3_backup_pagecount(backup);
  const int finish = sqlite3_backup_finish(backup);
  CheckSqlite(to, rc == SQLITE_DONE ? finish : rc, what);
  return pages;
}

// Integrity and schema of a database file; throws StorageError unless it is a sound cleanmap file.
int CheckDatabase(sqlite3* db, const std::string& path) {
  const std::string integrity = ScalarText(db, "PRAGMA integrity_check");
  if (integrity != "ok") {
    throw StorageError("'" + path + "' fails its integrity check: " + integrity);
  }
  const int version = std::stoi(ScalarText(db, "PRAGMA user_version"));
  if (version < 1 || version > kSchemaVersion) {
    throw StorageError("'" + path + "' is not a cleanmap database this build reads (schema " +
                       std::to_string(version) + ", expected 1.." + std::to_string(kSchemaVersion) +
                       ")");
  }
  return version;
}

void Fsync(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw StorageError("cannot open '" + path + "' to sync it");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw StorageError("cannot sync '" + path + "' to disk");
}

BackupReport Copy(const std::string& source, const std::string& destination, bool restore) {
  const char* source_kind = restore ? "backup" : "database";
  for (const std::string& path : {source, destination}) {
    if (IsPostgresUrl(path)) {
      throw InvalidInput(
          "backup and restore copy SQLite files; a PostgreSQL store is backed up by PostgreSQL "
          "(pg_dump, or base backups with WAL archiving)");
    }
  }
  if (!std::filesystem::exists(source)) {
    throw StorageError(std::string("no ") + source_kind + " '" + source + "'");
  }
  DbHandle from = Open(source, SQLITE_OPEN_READONLY, source_kind);
  BackupReport report;
  report.schema_version = CheckDatabase(from.get(), source);
  const std::string staging = destination + ".partial";
  std::filesystem::remove(staging);
  {
    DbHandle to = Open(staging, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, "copy");
    report.pages = CopyPages(from.get(), to.get(), "copying '" + source + "'");
    CheckDatabase(to.get(), staging);
    // One self-contained file: the copy is not left in WAL mode.
    ScalarText(to.get(), "PRAGMA journal_mode=DELETE");
  }
  Fsync(staging);
  if (restore) {
    // The database's old WAL and index must not be replayed over the restored file.
    for (const char* suffix : {"-wal", "-shm"}) std::filesystem::remove(destination + suffix);
  }
  std::filesystem::rename(staging, destination);
  report.bytes = static_cast<int64_t>(std::filesystem::file_size(destination));
  return report;
}

}  // namespace

BackupReport BackupDatabase(const std::string& source, const std::string& destination) {
  return Copy(source, destination, false);
}

BackupReport RestoreDatabase(const std::string& backup, const std::string& database) {
  return Copy(backup, database, true);
}

}  // namespace cleanmap::mapstore

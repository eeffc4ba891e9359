// The embedded backend of database.h: one SQLite connection with cached prepared statements.
// Errors become cleanmap::StorageError with SQLite's message (and a plain-words hint for the
// common faults: full disk, read-only, locked).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>

#include "mapstore/database.h"

struct sqlite3;
struct sqlite3_stmt;

namespace cleanmap::mapstore {

struct SqliteOptions {
  bool read_only = false;
  bool synchronous_full = true;  // fsync on every commit: survives power loss, not only crashes
  int busy_timeout_ms = 5000;    // how long to wait for another process's lock
};

class SqliteDb : public Database {
 public:
  // Opens (creating unless read_only) the file and switches it to WAL mode.
  SqliteDb(const std::string& path, const SqliteOptions& options);
  ~SqliteDb() override;
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;

  void Exec(std::string_view sql) override;
  Statement Prepare(std::string_view sql) override;
  int64_t Changes() const override;
  // BEGIN IMMEDIATE: takes the write lock up front, so no deadlock between readers that upgrade.
  void BeginWrite() override { Exec("BEGIN IMMEDIATE"); }
  void Commit() override { Exec("COMMIT"); }
  void Rollback() override { Exec("ROLLBACK"); }
  const std::string& name() const override { return path_; }

  int UserVersion();
  void SetUserVersion(int version);
  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  std::unordered_map<std::string, sqlite3_stmt*> statements_;
};

// Throws StorageError for a non-OK SQLite result code.
void CheckSqlite(sqlite3* db, int rc, std::string_view what);

}  // namespace cleanmap::mapstore

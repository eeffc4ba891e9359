// A thin RAII layer over the SQLite C API: one connection, cached prepared statements, and
// transactions that roll back unless committed. Errors become cleanmap::StorageError with
// SQLite's message (and a plain-words hint for the common faults: full disk, read-only, locked).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>

struct sqlite3;
struct sqlite3_stmt;

namespace cleanmap::mapstore {

class Statement {
 public:
  // A handle to a statement cached by SqliteDb; resetting it on destruction releases its read
  // snapshot, so a half-read SELECT never pins an old view of the database.
  Statement(sqlite3* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  ~Statement();
  Statement(Statement&& other) noexcept : db_(other.db_), stmt_(other.stmt_) {
    other.stmt_ = nullptr;
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& operator=(Statement&&) = delete;

  Statement& Bind(int index, double value);
  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, int value) { return Bind(index, int64_t{value}); }
  Statement& Bind(int index, std::string_view text);
  Statement& Bind(int index, const char* text) { return Bind(index, std::string_view(text)); }
  Statement& BindBlob(int index, std::string_view bytes);
  Statement& BindNull(int index);

  // Steps once; true while a row is available.
  bool Step();
  // Steps to completion (for writes).
  void Run();
  void Reset();

  bool IsNull(int column) const;
  double ColumnDouble(int column) const;
  int64_t ColumnInt(int column) const;
  std::string ColumnText(int column) const;
  std::string_view ColumnBlob(int column) const;  // valid until the next Step/Reset

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_;
};

struct SqliteOptions {
  bool read_only = false;
  bool synchronous_full = true;  // fsync on every commit: survives power loss, not only crashes
  int busy_timeout_ms = 5000;    // how long to wait for another process's lock
};

class SqliteDb {
 public:
  // Opens (creating unless read_only) the file and switches it to WAL mode.
  SqliteDb(const std::string& path, const SqliteOptions& options);
  ~SqliteDb();
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;

  void Exec(std::string_view sql);
  // A cached prepared statement, reset and with bindings cleared.
  Statement Prepare(std::string_view sql);
  int64_t Changes() const;
  int UserVersion();
  void SetUserVersion(int version);
  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  std::unordered_map<std::string, sqlite3_stmt*> statements_;
};

// BEGIN IMMEDIATE on construction (takes the write lock up front, so no deadlock between readers
// that upgrade); ROLLBACK on destruction unless Commit() succeeded.
class Transaction {
 public:
  explicit Transaction(SqliteDb& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit();

 private:
  SqliteDb& db_;
  bool done_ = false;
};

// Throws StorageError for a non-OK SQLite result code.
void CheckSqlite(sqlite3* db, int rc, std::string_view what);

}  // namespace cleanmap::mapstore

#include "mapstore/sqlite_db.h"

#include <sqlite3.h>
#include <unistd.h>

#include <cerrno>

#include "common/errors.h"

namespace cleanmap::mapstore {
namespace {

std::string Hint(int rc) {
  switch (rc & 0xff) {
    case SQLITE_FULL:
      return " (the disk or the database is full)";
    case SQLITE_READONLY:
      return " (the database file or its folder is read-only)";
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return " (the database is locked by another process)";
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return " (the file is not a valid cleanmap database, or it is corrupt)";
    case SQLITE_CANTOPEN:
      return " (the file or its folder cannot be opened)";
    case SQLITE_IOERR:
      return " (an I/O error)";
    default:
      return "";
  }
}

}  // namespace

void CheckSqlite(sqlite3* db, int rc, std::string_view what) {
  if (rc == SQLITE_OK || rc == SQLITE_ROW || rc == SQLITE_DONE) return;
  std::string message(what);
  message += ": ";
  message += db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  message += Hint(rc);
  throw StorageError(message);
}

namespace {

// One use of a cached statement; resetting it on destruction releases its read snapshot, so a
// half-read SELECT never pins an old view of the database.
class SqliteStatement : public StatementBackend {
 public:
  SqliteStatement(sqlite3* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  ~SqliteStatement() override { sqlite3_reset(stmt_); }
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;

  void Bind(int index, double value) override {
    CheckSqlite(db_, sqlite3_bind_double(stmt_, index, value), "bind");
  }
  void Bind(int index, int64_t value) override {
    CheckSqlite(db_, sqlite3_bind_int64(stmt_, index, value), "bind");
  }
  void BindText(int index, std::string_view text) override {
    CheckSqlite(db_,
                sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()),
                                  SQLITE_TRANSIENT),
                "bind");
  }
  void BindBlob(int index, std::string_view bytes) override {
    CheckSqlite(db_,
                sqlite3_bind_blob(stmt_, index, bytes.data(), static_cast<int>(bytes.size()),
                                  SQLITE_TRANSIENT),
                "bind");
  }
  void BindNull(int index) override { CheckSqlite(db_, sqlite3_bind_null(stmt_, index), "bind"); }

  bool Step() override {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    const std::string sql = sqlite3_sql(stmt_);
    sqlite3_reset(stmt_);
    CheckSqlite(db_, rc, "SQL '" + sql.substr(0, 60) + "'");
    return false;
  }
  void Reset() override {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  bool IsNull(int column) const override {
    return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
  }
  double ColumnDouble(int column) const override { return sqlite3_column_double(stmt_, column); }
  int64_t ColumnInt(int column) const override { return sqlite3_column_int64(stmt_, column); }
  std::string ColumnText(int column) const override {
    const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
    return text == nullptr ? std::string() : std::string(text, sqlite3_column_bytes(stmt_, column));
  }
  std::string_view ColumnBlob(int column) const override {
    const void* data = sqlite3_column_blob(stmt_, column);
    const int size = sqlite3_column_bytes(stmt_, column);
    return data == nullptr ? std::string_view()
                           : std::string_view(static_cast<const char*>(data), size);
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_;
};

}  // namespace

// For a store opened to write: a read-only file or folder is named as such, up front (SQLite would
// only say it cannot open its journal).
static void RequireWritable(const std::string& path) {
  std::string folder = path.substr(0, path.find_last_of('/') + 1);
  if (folder.empty()) folder = ".";
  for (const std::string& target : {path, folder}) {
    if (::access(target.c_str(), F_OK) != 0) continue;  // a file not created yet
    if (::access(target.c_str(), W_OK) != 0) {
      const int error = errno;
      throw StorageError("database '" + path + "' cannot be written: '" + target + "' is " +
                         (error == EROFS ? "on a read-only file system" : "read-only") +
                         "; cleanmap needs to write the file and its journal beside it");
    }
  }
}

SqliteDb::SqliteDb(const std::string& path, const SqliteOptions& options) : path_(path) {
  if (!options.read_only && path != ":memory:") RequireWritable(path);
  const int flags =
      options.read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw StorageError("cannot open database '" + path + "': " + message + Hint(rc));
  }
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, options.busy_timeout_ms);
  try {
    if (!options.read_only) Exec("PRAGMA journal_mode=WAL");
    Exec(options.synchronous_full ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
    Exec("PRAGMA foreign_keys=ON");
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

SqliteDb::~SqliteDb() {
  for (auto& [sql, stmt] : statements_) sqlite3_finalize(stmt);
  sqlite3_close(db_);
}

void SqliteDb::Exec(std::string_view sql) {
  char* error = nullptr;
  const std::string text(sql);
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &error);
  if (rc != SQLITE_OK) {
    std::string message = error != nullptr ? error : sqlite3_errstr(rc);
    sqlite3_free(error);
    throw StorageError("SQL '" + text.substr(0, 60) + "': " + message + Hint(rc));
  }
}

Statement SqliteDb::Prepare(std::string_view sql) {
  std::string key(sql);
  auto it = statements_.find(key);
  if (it == statements_.end()) {
    sqlite3_stmt* stmt = nullptr;
    CheckSqlite(db_,
                sqlite3_prepare_v3(db_, key.c_str(), static_cast<int>(key.size()),
                                   SQLITE_PREPARE_PERSISTENT, &stmt, nullptr),
                "prepare '" + key.substr(0, 60) + "'");
    it = statements_.emplace(std::move(key), stmt).first;
  }
  sqlite3_reset(it->second);
  sqlite3_clear_bindings(it->second);
  return Statement(std::make_unique<SqliteStatement>(db_, it->second));
}

int64_t SqliteDb::Changes() const { return sqlite3_changes64(db_); }

int SqliteDb::UserVersion() {
  Statement s = Prepare("PRAGMA user_version");
  s.Step();
  const int v = static_cast<int>(s.ColumnInt(0));
  s.Reset();
  return v;
}

void SqliteDb::SetUserVersion(int version) {
  Exec("PRAGMA user_version=" + std::to_string(version));
}

}  // namespace cleanmap::mapstore

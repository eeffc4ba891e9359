// The fleet backend of database.h: one libpq connection to a PostgreSQL database that several
// cleanmap processes share. Statements are prepared once per connection (server-side, named by
// a counter) with `?` rewritten to `$N`; text and numbers travel as text, blobs as binary bytea.
// A write transaction takes one transaction-scoped advisory lock first, so writers across
// processes take turns exactly as SQLite's one writer does, and every read in it sees what the
// previous writer committed. mapstore-internal.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>

#include "mapstore/database.h"

struct pg_conn;

namespace cleanmap::mapstore {

struct PostgresOptions {
  bool read_only = false;      // every transaction READ ONLY
  int lock_timeout_ms = 5000;  // how long a writer waits for another process's turn
};

struct PreparedStatement {
  std::string name;  // the server-side name
  std::string sql;   // as the repository wrote it, for messages
  int parameters = 0;
};

class PostgresDb : public Database {
 public:
  // Connects; throws StorageError naming the URL (without its password) if it cannot.
  PostgresDb(const std::string& url, const PostgresOptions& options);
  ~PostgresDb() override;
  PostgresDb(const PostgresDb&) = delete;
  PostgresDb& operator=(const PostgresDb&) = delete;

  void Exec(std::string_view sql) override;
  Statement Prepare(std::string_view sql) override;
  int64_t Changes() const override { return changes_; }
  void BeginWrite() override;
  // Throws StorageError if PostgreSQL rolled the transaction back instead (an earlier statement
  // in it failed): nothing is acknowledged that was not committed.
  void Commit() override;
  void Rollback() override;
  const std::string& name() const override { return name_; }

  pg_conn* handle() const { return conn_; }
  void set_changes(int64_t changes) { changes_ = changes; }

 private:
  void Connect();
  // Reconnects if the server dropped the connection (a restart): prepared statements are lost
  // with it. Inside a transaction the error is the caller's: its work is gone.
  void EnsureConnected();

  std::string url_;
  std::string name_;
  PostgresOptions options_;
  pg_conn* conn_ = nullptr;
  bool in_transaction_ = false;
  int64_t changes_ = 0;
  std::unordered_map<std::string, PreparedStatement> statements_;
};

// `sql` with SQLite's positional parameters (`?` numbered left to right, `?N` the N-th) as
// PostgreSQL's `$N`, outside quoted strings and identifiers; `*parameters` receives the highest.
std::string ToPostgresParameters(std::string_view sql, int* parameters);

}  // namespace cleanmap::mapstore

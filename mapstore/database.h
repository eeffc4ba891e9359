// The map store's one seam to its database: a connection that runs SQL, prepared statements
// with positional parameters (`?`, or `?N` for the N-th) and write transactions. SQLite
// (sqlite_db.h, the embedded default) and PostgreSQL (postgres_db.h, for fleets) implement it; the
// repositories write one SQL text for both, in the dialect the two share (ON CONFLICT upserts,
// explicit comparisons, aliased subqueries). Errors become cleanmap::StorageError with the
// database's message. mapstore-internal.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace cleanmap::mapstore {

// One execution of a prepared statement, as a backend runs it.
class StatementBackend {
 public:
  virtual ~StatementBackend() = default;
  virtual void Bind(int index, double value) = 0;  // NaN binds NULL, as SQLite stores it
  virtual void Bind(int index, int64_t value) = 0;
  virtual void BindText(int index, std::string_view text) = 0;
  virtual void BindBlob(int index, std::string_view bytes) = 0;
  virtual void BindNull(int index) = 0;
  virtual bool Step() = 0;
  virtual void Reset() = 0;  // and clears the bindings
  virtual bool IsNull(int column) const = 0;
  virtual double ColumnDouble(int column) const = 0;
  virtual int64_t ColumnInt(int column) const = 0;
  virtual std::string ColumnText(int column) const = 0;
  virtual std::string_view ColumnBlob(int column) const = 0;
};

class Statement {
 public:
  explicit Statement(std::unique_ptr<StatementBackend> backend) : backend_(std::move(backend)) {}

  Statement& Bind(int index, double value) {
    backend_->Bind(index, value);
    return *this;
  }
  Statement& Bind(int index, int64_t value) {
    backend_->Bind(index, value);
    return *this;
  }
  Statement& Bind(int index, int value) { return Bind(index, int64_t{value}); }
  Statement& Bind(int index, std::string_view text) {
    backend_->BindText(index, text);
    return *this;
  }
  Statement& Bind(int index, const char* text) { return Bind(index, std::string_view(text)); }
  Statement& BindBlob(int index, std::string_view bytes) {
    backend_->BindBlob(index, bytes);
    return *this;
  }
  Statement& BindNull(int index) {
    backend_->BindNull(index);
    return *this;
  }

  // Steps once; true while a row is available.
  bool Step() { return backend_->Step(); }
  // Steps to completion (for writes).
  void Run() {
    while (Step()) {
    }
  }
  void Reset() { backend_->Reset(); }

  bool IsNull(int column) const { return backend_->IsNull(column); }
  double ColumnDouble(int column) const { return backend_->ColumnDouble(column); }
  int64_t ColumnInt(int column) const { return backend_->ColumnInt(column); }
  std::string ColumnText(int column) const { return backend_->ColumnText(column); }
  // Valid until the next Step or Reset.
  std::string_view ColumnBlob(int column) const { return backend_->ColumnBlob(column); }

 private:
  std::unique_ptr<StatementBackend> backend_;
};

class Database {
 public:
  virtual ~Database() = default;
  // Runs one or more statements without parameters (DDL, transaction control).
  virtual void Exec(std::string_view sql) = 0;
  // A statement, cached by SQL text on this connection, with no bindings.
  virtual Statement Prepare(std::string_view sql) = 0;
  // Rows changed by the last write statement.
  virtual int64_t Changes() const = 0;
  // A write transaction. One writer at a time across every process that shares the database
  // (SQLite's write lock; a PostgreSQL advisory lock), taken before the first read, so a
  // read-modify-write inside it never races another server's.
  virtual void BeginWrite() = 0;
  virtual void Commit() = 0;
  virtual void Rollback() = 0;
  // The file or URL (without its password), for messages.
  virtual const std::string& name() const = 0;
};

// BeginWrite on construction; rolls back on destruction unless Commit() succeeded.
class Transaction {
 public:
  explicit Transaction(Database& db) : db_(db) { db_.BeginWrite(); }
  ~Transaction() {
    if (done_) return;
    try {
      db_.Rollback();
    } catch (...) {
      // A failed rollback leaves the database to roll back itself (SQLite at the next open,
      // PostgreSQL when the connection closes); nothing else to do here.
    }
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit() {
    db_.Commit();
    done_ = true;
  }

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace cleanmap::mapstore

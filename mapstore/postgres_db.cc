#include "mapstore/postgres_db.h"

#include <libpq-fe.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>
#include <vector>

#include "common/errors.h"
#include "mapstore/map_store.h"

namespace cleanmap::mapstore {
namespace {

// The one advisory lock every writer takes: "clmp" in ASCII.
constexpr int64_t kWriterLock = 0x636c6d70;

std::string Hint(const PGresult* result) {
  const char* state = result ? PQresultErrorField(result, PG_DIAG_SQLSTATE) : nullptr;
  const std::string code = state ? state : "";
  if (code == "25006") return " (the store is open read-only)";
  if (code == "55P03") return " (another cleanmap process kept the write turn too long)";
  if (code == "53100") return " (the database server's disk is full)";
  if (code.rfind("08", 0) == 0 || code.empty()) return " (is the PostgreSQL server reachable?)";
  return "";
}

[[noreturn]] void Fail(pg_conn* conn, const PGresult* result, std::string_view what) {
  std::string message(what);
  message += ": ";
  std::string error = result ? PQresultErrorMessage(result) : "";
  if (error.empty()) error = PQerrorMessage(conn);
  while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.pop_back();
  message += error + Hint(result);
  throw StorageError(message);
}

// Owns a PGresult.
struct ResultDeleter {
  void operator()(PGresult* r) const { PQclear(r); }
};
using Result = std::unique_ptr<PGresult, ResultDeleter>;

void Check(pg_conn* conn, const Result& result, std::string_view sql) {
  const ExecStatusType status = result ? PQresultStatus(result.get()) : PGRES_FATAL_ERROR;
  if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) return;
  Fail(conn, result.get(), "SQL '" + std::string(sql.substr(0, 60)) + "'");
}

int64_t ChangedRows(const PGresult* result) {
  const char* n = PQcmdTuples(const_cast<PGresult*>(result));
  return n && *n ? std::strtoll(n, nullptr, 10) : 0;
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// bytea's hex text output ("\x0a1b...") as bytes.
std::string DecodeBytea(std::string_view text) {
  if (text.size() < 2 || text[0] != '\\' || text[1] != 'x' || text.size() % 2 != 0) {
    throw StorageError("PostgreSQL sent bytea not in hex format");
  }
  std::string bytes((text.size() - 2) / 2, '\0');
  for (size_t i = 0; i < bytes.size(); ++i) {
    const int hi = HexDigit(text[2 + 2 * i]), lo = HexDigit(text[3 + 2 * i]);
    if (hi < 0 || lo < 0) throw StorageError("PostgreSQL sent a malformed bytea");
    bytes[i] = static_cast<char>(hi * 16 + lo);
  }
  return bytes;
}

// One execution of a prepared statement: the bindings, then the whole result (rows are read
// into memory at the first Step, so statements may nest as they do on SQLite).
class PostgresStatement : public StatementBackend {
 public:
  PostgresStatement(PostgresDb& db, PreparedStatement prepared)
      : db_(db), prepared_(std::move(prepared)) {
    Reset();
  }

  void Bind(int index, double value) override {
    if (std::isnan(value)) return BindNull(index);
    if (std::isinf(value)) return Set(index, value > 0 ? "Infinity" : "-Infinity", 0);
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, value).ptr;
    Set(index, std::string(text, end), 0);
  }
  void Bind(int index, int64_t value) override { Set(index, std::to_string(value), 0); }
  // libpq ends text at a NUL byte: refused, never cut short (SQLite would keep it whole).
  void BindText(int index, std::string_view text) override {
    if (text.find('\0') != std::string_view::npos) {
      throw InvalidInput("text with a NUL character cannot be stored");
    }
    Set(index, std::string(text), 0);
  }
  void BindBlob(int index, std::string_view bytes) override { Set(index, std::string(bytes), 1); }
  void BindNull(int index) override {
    Slot(index);
    null_[index - 1] = true;
  }

  bool Step() override {
    if (!result_) {
      Execute();
      row_ = 0;
    } else {
      ++row_;
    }
    blobs_.assign(blobs_.size(), std::nullopt);
    return row_ < rows_;
  }

  void Reset() override {
    result_.reset();
    rows_ = row_ = 0;
    const auto n = static_cast<size_t>(prepared_.parameters);
    values_.assign(n, std::string());
    null_.assign(n, true);
    formats_.assign(n, 0);
  }

  bool IsNull(int column) const override { return PQgetisnull(result_.get(), row_, column); }
  double ColumnDouble(int column) const override {
    return IsNull(column) ? 0.0 : std::strtod(Value(column), nullptr);
  }
  int64_t ColumnInt(int column) const override {
    return IsNull(column) ? 0 : std::strtoll(Value(column), nullptr, 10);
  }
  std::string ColumnText(int column) const override {
    return std::string(Value(column),
                       static_cast<size_t>(PQgetlength(result_.get(), row_, column)));
  }
  std::string_view ColumnBlob(int column) const override {
    if (IsNull(column)) return {};
    auto& blob = blobs_.at(static_cast<size_t>(column));
    if (!blob) blob = DecodeBytea(ColumnText(column));
    return *blob;
  }

 private:
  void Slot(int index) {
    if (index < 1 || index > prepared_.parameters) {
      throw StorageError("bind: no parameter " + std::to_string(index));
    }
  }
  void Set(int index, std::string value, int format) {
    Slot(index);
    const auto i = static_cast<size_t>(index - 1);
    values_[i] = std::move(value);
    null_[i] = false;
    formats_[i] = format;
  }
  const char* Value(int column) const { return PQgetvalue(result_.get(), row_, column); }

  void Execute() {
    const auto n = static_cast<size_t>(prepared_.parameters);
    std::vector<const char*> values(n);
    std::vector<int> lengths(n);
    for (size_t i = 0; i < n; ++i) {
      values[i] = null_[i] ? nullptr : values_[i].data();
      lengths[i] = static_cast<int>(values_[i].size());
    }
    result_.reset(PQexecPrepared(db_.handle(), prepared_.name.c_str(), prepared_.parameters,
                                 values.data(), lengths.data(), formats_.data(), 0));
    Check(db_.handle(), result_, prepared_.sql);
    rows_ = PQntuples(result_.get());
    blobs_.assign(static_cast<size_t>(PQnfields(result_.get())), std::nullopt);
    if (PQresultStatus(result_.get()) == PGRES_COMMAND_OK)
      db_.set_changes(ChangedRows(result_.get()));
  }

  PostgresDb& db_;
  PreparedStatement prepared_;
  std::vector<std::string> values_;
  std::vector<bool> null_;
  std::vector<int> formats_;
  Result result_;
  int rows_ = 0;
  int row_ = 0;
  mutable std::vector<std::optional<std::string>> blobs_;  // decoded on first read, per row
};

}  // namespace

bool IsPostgresUrl(std::string_view path) {
  return path.rfind("postgresql://", 0) == 0 || path.rfind("postgres://", 0) == 0;
}

namespace {

// `user:password@` in the authority.
std::string RedactAuthority(std::string_view url) {
  const size_t scheme = url.find("://");
  const size_t at = url.find('@');
  if (scheme == std::string_view::npos || at == std::string_view::npos) return std::string(url);
  const size_t colon = url.find(':', scheme + 3);
  if (colon == std::string_view::npos || colon > at) return std::string(url);
  return std::string(url.substr(0, colon + 1)) + "***" + std::string(url.substr(at));
}

}  // namespace

std::string RedactedUrl(std::string_view url) {
  std::string out = RedactAuthority(url);
  // `password=...` among the query parameters.
  for (size_t at = out.find("password="); at != std::string::npos;
       at = out.find("password=", at + 1)) {
    if (at == 0 || (out[at - 1] != '?' && out[at - 1] != '&')) continue;
    const size_t value = at + 9, end = std::min(out.find('&', value), out.size());
    out.replace(value, end - value, "***");
  }
  return out;
}

std::string ToPostgresParameters(std::string_view sql, int* parameters) {
  std::string out;
  out.reserve(sql.size() + 16);
  int next = 0, highest = 0;
  char quote = 0;
  for (size_t i = 0; i < sql.size(); ++i) {
    const char c = sql[i];
    if (quote) {
      if (c == quote) quote = 0;
      out += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      out += c;
    } else if (c == '?') {
      size_t end = i + 1;
      while (end < sql.size() && sql[end] >= '0' && sql[end] <= '9') ++end;
      const int number =
          end > i + 1 ? std::atoi(std::string(sql.substr(i + 1, end - i - 1)).c_str()) : ++next;
      highest = std::max(highest, number);
      out += "$" + std::to_string(number);
      i = end - 1;
    } else {
      out += c;
    }
  }
  *parameters = highest;
  return out;
}

PostgresDb::PostgresDb(const std::string& url, const PostgresOptions& options)
    : url_(url), name_(RedactedUrl(url)), options_(options) {
  Connect();  // on failure it closes what it opened: the destructor would not run
}

PostgresDb::~PostgresDb() { PQfinish(conn_); }

void PostgresDb::Connect() {
  if (conn_ == nullptr) {
    conn_ = PQconnectdb(url_.c_str());
  } else {
    PQreset(conn_);
  }
  statements_.clear();
  try {
    if (PQstatus(conn_) != CONNECTION_OK) {
      std::string error = PQerrorMessage(conn_);
      while (!error.empty() && error.back() == '\n') error.pop_back();
      throw StorageError("cannot connect to database '" + name_ + "': " + error);
    }
    PQsetNoticeProcessor(
        conn_, [](void*, const char*) {}, nullptr);  // no NOTICEs on stderr
    // Commits always wait for the server's WAL flush: acknowledged means on its disk.
    // extra_float_digits 3: every double comes back exactly whatever the server's default
    // (times are key columns).
    Exec("SET synchronous_commit = on; SET lock_timeout = " +
         std::to_string(options_.lock_timeout_ms) +
         "; SET bytea_output = hex; SET extra_float_digits = 3; SET client_min_messages = warning" +
         (options_.read_only ? "; SET default_transaction_read_only = on" : ""));
  } catch (...) {
    // Never keep a connection without its settings (read-only, timeouts): the next use makes a
    // fresh one.
    PQfinish(conn_);
    conn_ = nullptr;
    throw;
  }
}

void PostgresDb::EnsureConnected() {
  if (PQstatus(conn_) == CONNECTION_OK) return;
  if (in_transaction_) throw StorageError("the connection to '" + name_ + "' was lost");
  Connect();
}

void PostgresDb::Exec(std::string_view sql) {
  const Result result(PQexec(conn_, std::string(sql).c_str()));
  Check(conn_, result, sql);
  changes_ = ChangedRows(result.get());
}

Statement PostgresDb::Prepare(std::string_view sql) {
  EnsureConnected();
  std::string key(sql);
  auto it = statements_.find(key);
  if (it == statements_.end()) {
    PreparedStatement prepared;
    const std::string text = ToPostgresParameters(sql, &prepared.parameters);
    prepared.name = "cm" + std::to_string(statements_.size());
    prepared.sql = key;
    const Result result(PQprepare(conn_, prepared.name.c_str(), text.c_str(), 0, nullptr));
    Check(conn_, result, "prepare '" + key.substr(0, 60) + "'");
    it = statements_.emplace(std::move(key), std::move(prepared)).first;
  }
  return Statement(std::make_unique<PostgresStatement>(*this, it->second));
}

void PostgresDb::BeginWrite() {
  EnsureConnected();
  Exec("BEGIN");
  in_transaction_ = true;
  try {
    Exec("SELECT pg_advisory_xact_lock(" + std::to_string(kWriterLock) + ")");
  } catch (...) {
    Rollback();
    throw;
  }
}

void PostgresDb::Commit() {
  in_transaction_ = false;
  const Result result(PQexec(conn_, "COMMIT"));
  Check(conn_, result, "COMMIT");
  if (std::string_view(PQcmdStatus(result.get())) != "COMMIT") {
    throw StorageError("the transaction on '" + name_ + "' was rolled back, not committed");
  }
}

void PostgresDb::Rollback() {
  in_transaction_ = false;
  Exec("ROLLBACK");
}

}  // namespace cleanmap::mapstore

#include "mapstore/token_watch.h"

#include "common/clock.h"
#include "mapstore/map_store.h"
#include "mapstore/postgres_db.h"
#include "mapstore/sqlite_db.h"
#include "mapstore/token_repository.h"

namespace cleanmap::mapstore {

TokenWatch::TokenWatch(const std::string& path) {
  if (IsPostgresUrl(path)) {
    PostgresOptions options;
    options.read_only = true;
    db_ = std::make_unique<PostgresDb>(path, options);
    postgres_ = true;
  } else {
    SqliteOptions options;
    options.read_only = true;
    db_ = std::make_unique<SqliteDb>(path, options);
  }
}

TokenWatch::~TokenWatch() = default;

bool TokenWatch::Changed() {
  // PostgreSQL has no data_version: tokens are only ever added or revoked (never deleted nor
  // restored), so these counts change exactly when the active set does.
  Statement version =
      db_->Prepare(postgres_ ? "SELECT count(*) * 1000003 + count(revoked_at) FROM tokens"
                             : "PRAGMA data_version");
  const int64_t now = version.Step() ? version.ColumnInt(0) : -1;
  const bool changed = now != seen_version_ || now < 0;
  seen_version_ = now;
  return changed;
}

std::vector<TokenRecord> TokenWatch::List() {
  const SystemClock unused;  // List stamps nothing
  return TokenRepository(*db_, unused).List();
}

}  // namespace cleanmap::mapstore

// The database a map-store test runs on. By default a SQLite file in the test's temporary
// folder; when CLEANMAP_TEST_POSTGRES holds the URL of a PostgreSQL server without a database
// name (the CTest copies of the map-store suites, "postgres.*", set it to the throwaway cluster
// of scripts/pg-cluster.sh), a fresh database there, dropped when the object goes away. So one
// test body checks both backends.
#pragma once

#include <libpq-fe.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "tests/testing/temp_dir.h"

namespace cleanmap::testing {

// The server URL the PostgreSQL copies of the suites run against, or "" for SQLite.
inline std::string TestPostgresServer() {
  const char* url = std::getenv("CLEANMAP_TEST_POSTGRES");
  return url ? url : "";
}

class TestDatabase {
 public:
  explicit TestDatabase(const TempDir& dir, std::string_view file = "map.db")
      : server_(TestPostgresServer()) {
    if (server_.empty()) {
      path_ = dir.File(file);
      return;
    }
    static std::atomic<int> counter{0};
    name_ = "test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
    Admin("DROP DATABASE IF EXISTS " + name_);
    Admin("CREATE DATABASE " + name_);
    path_ = server_ + "/" + name_;
  }
  ~TestDatabase() {
    if (name_.empty()) return;
    try {
      Admin("DROP DATABASE IF EXISTS " + name_ + " WITH (FORCE)");
    } catch (...) {
      // The cluster is thrown away after the run; a database left behind costs only its disk.
    }
  }
  TestDatabase(const TestDatabase&) = delete;
  TestDatabase& operator=(const TestDatabase&) = delete;

  // MapStoreConfig::path (and --db) for the test's store.
  const std::string& path() const { return path_; }
  bool postgres() const { return !name_.empty(); }

 private:
  // Runs one statement in the server's "postgres" database; throws with its error.
  void Admin(const std::string& sql) const {
    PGconn* conn = PQconnectdb((server_ + "/postgres").c_str());
    PQsetNoticeProcessor(
        conn, [](void*, const char*) {}, nullptr);  // "does not exist, skipping"
    PGresult* result = PQstatus(conn) == CONNECTION_OK ? PQexec(conn, sql.c_str()) : nullptr;
    const bool ok = result && PQresultStatus(result) == PGRES_COMMAND_OK;
    const std::string error = PQerrorMessage(conn);
    PQclear(result);
    PQfinish(conn);
    if (!ok) throw std::runtime_error(sql + ": " + error);
  }

  std::string server_;
  std::string name_;
  std::string path_;
};

}  // namespace cleanmap::testing

// The store's tokens through a connection of their own: authentication reads them without
// waiting behind the store's writer (whose lock a long mission end holds for seconds), and sees a
// token created or revoked by any process (`cleanmap token revoke` beside the server) on the
// next request, not after a cache's age.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mapstore/types.h"

namespace cleanmap::mapstore {

class Database;

class TokenWatch {
 public:
  // A read-only connection to the store's file or PostgreSQL database. Throws StorageError if it
  // cannot be opened.
  explicit TokenWatch(const std::string& path);
  ~TokenWatch();

  // Whether anything was committed to the file, by any connection, since the last call (SQLite's
  // data_version: no disk read), or on PostgreSQL whether a token was added or revoked. The
  // first call answers true.
  bool Changed();
  std::vector<TokenRecord> List();
  // Makes the next Changed() answer true: a List() that failed after a change is tried again.
  void Forget() { seen_version_ = -1; }

 private:
  std::unique_ptr<Database> db_;
  bool postgres_ = false;
  int64_t seen_version_ = -1;
};

}  // namespace cleanmap::mapstore

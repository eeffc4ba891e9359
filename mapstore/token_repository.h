// The tokens table: API tokens by name and role, stored as SHA-256 hashes only; revoking one
// stamps it instead of deleting it, so a revoked name stays taken. mapstore-internal.
//
// Like every repository here, it only runs SQL: the caller (MapStore) holds its mutex and, for
// writes, an open Transaction; it never locks, opens transactions or calls another repository.
#pragma once

#include <string>
#include <vector>

#include "common/clock.h"
#include "mapstore/types.h"

namespace cleanmap::mapstore {

class Database;

// Throws InvalidInput unless the name has 1..128 characters and the role is robot, operator or
// viewer.
void ValidateToken(const TokenRecord& token);

class TokenRepository {
 public:
  TokenRepository(Database& db, const Clock& clock) : db_(db), clock_(clock) {}

  void Insert(const TokenRecord& token);  // Conflict if the name is taken
  bool Revoke(const std::string& name);   // false if unknown or revoked already
  std::vector<TokenRecord> List();        // by name

 private:
  Database& db_;
  const Clock& clock_;  // stamps created_at and revoked_at
};

}  // namespace cleanmap::mapstore

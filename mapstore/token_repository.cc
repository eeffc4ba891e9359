#include "mapstore/token_repository.h"

#include <algorithm>

#include "common/errors.h"
#include "mapstore/database.h"
#include "mapstore/limits.h"
#include "mapstore/store_util.h"

namespace cleanmap::mapstore {

void ValidateToken(const TokenRecord& token) {
  if (!ValidName(token.name, 128, ",")) {  // `token list` prints names as CSV
    throw InvalidInput(
        "token name must be 1..128 characters, without commas or control characters");
  }
  if (token.role != "robot" && token.role != "operator" && token.role != "viewer" &&
      token.role != "feed") {
    throw InvalidInput("token role must be robot, operator, viewer or feed, not '" + token.role +
                       "'");
  }
  if (token.role == "feed" && token.sites.size() != 1) {
    throw InvalidInput("a feed token is for exactly one site (--site)");
  }
  if (!token.robot.empty() && (token.role != "robot" || !ValidName(token.robot, 64, ","))) {
    throw InvalidInput("a token's robot scope is for robot tokens: 1..64 characters, no commas");
  }
  for (const std::string& site : token.sites) {
    if (!ValidName(site, 128, ",/")) throw InvalidInput("a token's site scope names site ids");
  }
}

void TokenRepository::Insert(const TokenRecord& token) {
  Statement exists = db_.Prepare("SELECT 1 FROM tokens WHERE name = ?");
  exists.Bind(1, token.name);
  if (exists.Step()) throw Conflict("a token named '" + token.name + "' exists");
  Statement insert = db_.Prepare(
      "INSERT INTO tokens(name, role, hash, created_at, robot, sites) VALUES(?, ?, ?, ?, ?, ?)");
  insert.Bind(1, token.name).Bind(2, token.role).BindBlob(3, token.hash).Bind(4, clock_.Now());
  if (!token.robot.empty()) insert.Bind(5, token.robot);
  if (!token.sites.empty()) insert.Bind(6, JoinLines(token.sites));
  insert.Run();
}

bool TokenRepository::Revoke(const std::string& name) {
  db_.Prepare("UPDATE tokens SET revoked_at = ? WHERE name = ? AND revoked_at IS NULL")
      .Bind(1, clock_.Now())
      .Bind(2, name)
      .Run();
  return db_.Changes() > 0;
}

std::vector<TokenRecord> TokenRepository::List() {
  std::vector<TokenRecord> tokens;
  Statement s = db_.Prepare(
      "SELECT name, role, hash, created_at, revoked_at, robot, sites FROM tokens ORDER BY name");
  while (s.Step()) {
    tokens.push_back({s.ColumnText(0), s.ColumnText(1), std::string(s.ColumnBlob(2)),
                      s.ColumnDouble(3), !s.IsNull(4), s.IsNull(5) ? "" : s.ColumnText(5),
                      s.IsNull(6) ? std::vector<std::string>{} : SplitLines(s.ColumnText(6))});
  }
  return tokens;
}

}  // namespace cleanmap::mapstore

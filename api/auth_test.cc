#include "api/auth.h"

#include <gtest/gtest.h>

#include <set>

#include "mapstore/map_store.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::api {
namespace {

TEST(AuthTest, TokensAreRandomAndOnlyTheirHashIsStored) {
  std::set<std::string> seen;
  for (int k = 0; k < 100; ++k) {
    const std::string token = GenerateToken();
    EXPECT_EQ(token.size(), 3u + 43u);
    EXPECT_EQ(token.rfind("cm_", 0), 0u);
    EXPECT_TRUE(seen.insert(token).second);
  }
  // SHA-256("abc"), FIPS 180-2 test vector.
  const std::string digest = HashToken("abc");
  ASSERT_EQ(digest.size(), 32u);
  EXPECT_EQ(static_cast<unsigned char>(digest[0]), 0xba);
  EXPECT_EQ(static_cast<unsigned char>(digest[31]), 0xad);

  testing::TempDir dir("auth_test");
  mapstore::MapStoreConfig config;
  config.path = dir.File("map.db");
  mapstore::MapStore store(config);
  const std::string token = IssueToken(store, "tablet", Role::kViewer);
  const auto stored = store.ListTokens();
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].hash, HashToken(token));
  EXPECT_EQ(stored[0].hash.find(token), std::string::npos);
}

TEST(AuthTest, AuthenticatesActiveTokensOnly) {
  testing::TempDir dir("auth_test");
  mapstore::MapStoreConfig config;
  config.path = dir.File("map.db");
  mapstore::MapStore store(config);
  const std::string robot = IssueToken(store, "robot-1", Role::kRobot);
  const std::string viewer = IssueToken(store, "tablet", Role::kViewer);
  TokenAuthenticator auth(store);
  ASSERT_TRUE(auth.Authenticate(robot));
  EXPECT_EQ(auth.Authenticate(robot)->role, Role::kRobot);
  EXPECT_EQ(auth.Authenticate(viewer)->token_name, "tablet");
  EXPECT_FALSE(auth.Authenticate(robot + "x"));
  EXPECT_FALSE(auth.Authenticate(""));
  EXPECT_FALSE(auth.Authenticate(std::string(10000, 'a')));
  // Tokens issued or revoked after the list was read count from the next request on, whichever
  // process changed them (another connection to the file stands for `cleanmap token` here).
  const std::string late = IssueToken(store, "late", Role::kOperator);
  EXPECT_TRUE(auth.Authenticate(late));
  mapstore::MapStore cli(config);
  cli.RevokeToken("robot-1");
  EXPECT_FALSE(auth.Authenticate(robot));
  EXPECT_TRUE(auth.Authenticate(viewer));
  store.RevokeToken("late");
  EXPECT_FALSE(auth.Authenticate(late));
  // Scopes come with the principal.
  const std::string scoped = IssueToken(store, "r7", Role::kRobot, "r7", {"shop", "depot"});
  const auto principal = auth.Authenticate(scoped);
  ASSERT_TRUE(principal);
  EXPECT_EQ(principal->robot, "r7");
  EXPECT_TRUE(principal->MayTouchSite("depot"));
  EXPECT_FALSE(principal->MayTouchSite("mall"));
  EXPECT_FALSE(principal->MayWriteFor("r8"));
}

}  // namespace
}  // namespace cleanmap::api

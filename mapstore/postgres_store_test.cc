// PostgreSQL only: several servers on one database, and the backend's own rules. The rest of the
// map-store suite runs on PostgreSQL as postgres.* (mapstore/CMakeLists.txt).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "common/errors.h"
#include "mapstore/map_store.h"
#include "mapstore/postgres_db.h"
#include "mapstore/token_watch.h"
#include "tests/testing/corridor_mission.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/test_database.h"

namespace cleanmap::mapstore {
namespace {

TEST(PostgresSqlTest, ParametersAreNumberedOutsideQuotes) {
  int parameters = 0;
  EXPECT_EQ(ToPostgresParameters("SELECT '?', \"a?\" FROM t WHERE a = ? AND b = ?", &parameters),
            "SELECT '?', \"a?\" FROM t WHERE a = $1 AND b = $2");
  EXPECT_EQ(parameters, 2);
  EXPECT_EQ(ToPostgresParameters("DELETE FROM t WHERE k = ?1 AND v < ?2 OR k = ?1", &parameters),
            "DELETE FROM t WHERE k = $1 AND v < $2 OR k = $1");
  EXPECT_EQ(parameters, 2);
}

TEST(PostgresSqlTest, PasswordsStayOutOfMessages) {
  EXPECT_EQ(RedactedUrl("postgresql://fleet:hunter2@db.example:5432/cleanmap"),
            "postgresql://fleet:***@db.example:5432/cleanmap");
  EXPECT_EQ(RedactedUrl("postgresql://fleet@db.example/cleanmap"),
            "postgresql://fleet@db.example/cleanmap");
  EXPECT_EQ(RedactedUrl("postgresql://db.example/cleanmap?user=fleet&password=hunter2&x=1"),
            "postgresql://db.example/cleanmap?user=fleet&password=***&x=1");
  EXPECT_EQ(RedactedUrl("postgresql:///cleanmap?password=hunter2"),
            "postgresql:///cleanmap?password=***");
  MapStoreConfig config;
  config.path = "postgresql://fleet:hunter2@%2Fnonexistent-socket-dir/cleanmap";
  try {
    MapStore store(config);
    FAIL() << "connected to nothing";
  } catch (const StorageError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("cannot connect"), std::string::npos) << message;
    EXPECT_EQ(message.find("hunter2"), std::string::npos) << message;
  }
}

class PostgresStoreTest : public ::testing::Test {
 protected:
  MapStoreConfig Config() const {
    MapStoreConfig config;
    config.path = db_.path();
    config.synchronous_full = false;
    return config;
  }
  double PersonSeconds(MapStore& store) {
    return store.QueryLayer("mall", maps::LayerName::kPersonSeconds, LayerSelector::Slot(10))
        .SumKnown();
  }

  testing::TempDir dir_{"postgres_store"};
  testing::TestDatabase db_{dir_};
};

// Two servers import into one site at once. Every mission end rewrites the site's slot
// aggregates (read, add, write), which the writers' turn keeps from interleaving (the next test
// checks the turn itself): no mission is lost from the maps or the zone sums.
TEST_F(PostgresStoreTest, TwoServersWriteOneSiteAtOnceAndNothingIsLost) {
  ASSERT_TRUE(db_.postgres()) << "run as postgres.PostgresStoreTest.*";
  MapStore a(Config()), b(Config());
  a.CreateSite(testing::RomeMall());
  a.PutZone("mall", {"corridor", {{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}});
  a.ImportMission(testing::CorridorMission("alone"));
  const double one = PersonSeconds(a);
  ASSERT_GT(one, 0.0);
  constexpr int kEach = 6;
  auto import = [](MapStore& store, int first) {
    for (int k = first; k < first + kEach; ++k) {
      store.ImportMission(testing::CorridorMission("m" + std::to_string(k), k + 1));
    }
  };
  std::thread first(import, std::ref(a), 0), second(import, std::ref(b), kEach);
  first.join();
  second.join();
  EXPECT_NEAR(PersonSeconds(a), (2 * kEach + 1) * one, 1e-6);
  EXPECT_NEAR(PersonSeconds(b), (2 * kEach + 1) * one, 1e-6);
  EXPECT_EQ(a.ListMissions("mall").size(), 2u * kEach + 1);
  // Each server sees the other's writes through the site's data version.
  EXPECT_EQ(a.DataVersion("mall"), b.DataVersion("mall"));
  const int64_t before = b.DataVersion("mall");
  a.ImportMission(testing::CorridorMission("late", 40));
  EXPECT_GT(b.DataVersion("mall"), before);
  // The zone's sums, kept in the same transactions, count every mission once.
  EXPECT_EQ(b.ReadZoneSums("mall").at("corridor").size(), 2u * kEach + 2);
}

// The writers' turn itself: while another connection holds it, a store's write waits, and gives
// up with a plain error after its busy timeout.
TEST_F(PostgresStoreTest, AWriteWaitsForAnotherServersTurn) {
  MapStore store(Config());
  store.CreateSite(testing::RomeMall());
  PostgresDb other(db_.path(), {});
  other.BeginWrite();
  std::atomic<bool> written{false};
  std::thread writer([&] {
    store.PutZone("mall", {"corridor", {{0, 0}, {1, 0}, {1, 1}}});
    written = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_FALSE(written) << "wrote during another server's write transaction";
  other.Commit();
  writer.join();
  EXPECT_TRUE(written);

  MapStoreConfig impatient = Config();
  impatient.busy_timeout_ms = 200;
  MapStore waiting(impatient);
  other.BeginWrite();
  try {
    waiting.DeleteZone("mall", "corridor");
    FAIL() << "no write turn, yet it wrote";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("write turn"), std::string::npos) << e.what();
  }
  other.Rollback();
  EXPECT_TRUE(waiting.DeleteZone("mall", "corridor"));  // the connection is usable again
}

TEST_F(PostgresStoreTest, AReadOnlyStoreReadsAndRefusesWrites) {
  MapStore writer(Config());
  writer.CreateSite(testing::RomeMall());
  MapStoreConfig config = Config();
  config.read_only = true;
  MapStore reader(config);
  EXPECT_EQ(reader.ListSites().size(), 1u);
  try {
    reader.PutZone("mall", {"corridor", {{0, 0}, {1, 0}, {1, 1}}});
    FAIL() << "a read-only store wrote";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("read-only"), std::string::npos) << e.what();
  }
  EXPECT_THROW(reader.CheckWritable(), StorageError);
  EXPECT_TRUE(writer.ListZones("mall").empty());
}

TEST_F(PostgresStoreTest, TokensCreatedOrRevokedByAnotherServerAreSeen) {
  MapStore store(Config());
  TokenWatch watch(db_.path());
  EXPECT_TRUE(watch.Changed());  // the first call
  EXPECT_FALSE(watch.Changed());
  store.CreateToken({"tablet", "viewer", std::string(32, 'h'), 0.0, false, "", {}});
  EXPECT_TRUE(watch.Changed());
  EXPECT_EQ(watch.List().size(), 1u);
  EXPECT_FALSE(watch.Changed());
  ASSERT_TRUE(store.RevokeToken("tablet"));
  EXPECT_TRUE(watch.Changed());
  EXPECT_TRUE(watch.List().front().revoked);
}

}  // namespace
}  // namespace cleanmap::mapstore

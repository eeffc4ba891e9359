#include "mapstore/map_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstring>

#include "common/errors.h"
#include "common/time_format.h"
#include "maps/weekly_hours.h"
#include "maps/zone_cells.h"
#include "maps/zone_presence.h"
#include "mapstore/postgres_db.h"
#include "mapstore/record_blob.h"
#include "mapstore/schema.h"
#include "mapstore/sqlite_db.h"
#include "tests/testing/corridor_mission.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/test_database.h"

namespace cleanmap::mapstore {
namespace {

class MapStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_.path = db_.path();
    config_.synchronous_full = false;
  }

  std::unique_ptr<MapStore> Open() { return std::make_unique<MapStore>(config_); }

  static maps::Site Rome() { return testing::RomeMall(); }
  static maps::MissionData CorridorMission(const std::string& id, int weeks_later = 0) {
    return testing::CorridorMission(id, weeks_later);
  }

  testing::TempDir dir_{"store_test"};
  testing::TestDatabase db_{dir_};
  MapStoreConfig config_;
  const int mon10_ = 10;  // slot mon-10
};

// Tests of SQLite's files themselves (old schemas written by hand, migrations): not run on
// PostgreSQL, whose stores begin at the current schema.
class SqliteFileTest : public MapStoreTest {};

TEST_F(MapStoreTest, SitesAreValidatedAndUnique) {
  auto store = Open();
  store->CreateSite(Rome());
  EXPECT_THROW(store->CreateSite(Rome()), Conflict);
  maps::Site bad = Rome();
  bad.id = "other";
  bad.timezone = "Europe/Atlantis";
  EXPECT_THROW(store->CreateSite(bad), InvalidInput);
  bad.timezone = "UTC";
  bad.slot_minutes = 7;
  EXPECT_THROW(store->CreateSite(bad), InvalidInput);
  bad.slot_minutes = 60;
  bad.id = "no spaces";
  EXPECT_THROW(store->CreateSite(bad), InvalidInput);
  ASSERT_EQ(store->ListSites().size(), 1u);
  EXPECT_EQ(store->GetSite("mall").timezone, "Europe/Rome");
  EXPECT_THROW(store->GetSite("nowhere"), NotFound);
}

TEST_F(MapStoreTest, ImportedMissionFillsHumanLayersOfItsSlot) {
  auto store = Open();
  store->CreateSite(Rome());
  store->ImportMission(CorridorMission("m1"));
  const maps::TiledLayer ps =
      store->QueryLayer("mall", maps::LayerName::kPersonSeconds, LayerSelector::Slot(mon10_));
  EXPECT_NEAR(ps.SumKnown(), 2 * 20.0, 1e-9);
  const maps::TiledLayer passes =
      store->QueryLayer("mall", maps::LayerName::kPasses, LayerSelector::Slot(mon10_));
  const geometry::GridGeometry g(0.2);
  EXPECT_DOUBLE_EQ(passes.Get(g.CellOf({0.0, 1.05})), 2.0);
  const maps::TiledLayer observed =
      store->QueryLayer("mall", maps::LayerName::kObservedSeconds, LayerSelector::Slot(mon10_));
  EXPECT_DOUBLE_EQ(observed.Get(g.CellOf({0.1, 0.1})), 600.0);
  EXPECT_TRUE(std::isnan(observed.Get(g.CellOf({30.0, 0.0}))));
  const maps::TiledLayer presence =
      store->QueryLayer("mall", maps::LayerName::kPresence, LayerSelector::Slot(mon10_));
  const double cell_ps = ps.Get(g.CellOf({0.0, 1.05}));
  EXPECT_NEAR(presence.Get(g.CellOf({0.0, 1.05})), cell_ps / 600.0, 1e-12);
  EXPECT_DOUBLE_EQ(presence.Get(g.CellOf({-3.0, -3.0})), 0.0);  // observed, nobody there
  // Another slot has nothing.
  EXPECT_EQ((store->QueryLayer("mall", maps::LayerName::kPersonSeconds, LayerSelector::Slot(11)))
                .SumKnown(),
            0.0);
}

TEST_F(MapStoreTest, ReimportDoesNotCountTwiceAndMissionsAddUp) {
  auto store = Open();
  store->CreateSite(Rome());
  store->ImportMission(CorridorMission("m1"));
  const double once =
      (store->QueryLayer("mall", maps::LayerName::kPersonSeconds, LayerSelector::Slot(mon10_)))
          .SumKnown();
  store->ImportMission(CorridorMission("m1"));
  EXPECT_DOUBLE_EQ(
      (store->QueryLayer("mall", maps::LayerName::kPersonSeconds, LayerSelector::Slot(mon10_)))
          .SumKnown(),
      once);
  store->ImportMission(CorridorMission("m2", 1));
  EXPECT_DOUBLE_EQ(
      (store->QueryLayer("mall", maps::LayerName::kPersonSeconds, LayerSelector::Slot(mon10_)))
          .SumKnown(),
      2 * once);
  // A corrected re-import replaces the old contribution.
  maps::MissionData shorter = CorridorMission("m2", 1);
  shorter.tracks.pop_back();
  store->ImportMission(shorter);
  EXPECT_NEAR(
      (store->QueryLayer("mall", maps::LayerName::kPersonSeconds, LayerSelector::Slot(mon10_)))
          .SumKnown(),
      once * 1.5, 1e-9);
  EXPECT_NEAR(
      (store->QueryLayer("mall", maps::LayerName::kPersonSeconds, LayerSelector::Mission("m2")))
          .SumKnown(),
      20.0, 1e-9);
}

// Two writers sending one track point (same track, same time) to different places: the second is
// a Conflict and stores nothing of its call; an identical retry is accepted and counted once.
TEST_F(MapStoreTest, AConflictingTrackPointIsRefusedAndAnIdenticalOneIsARetry) {
  auto store = Open();
  store->CreateSite(Rome());
  maps::Mission m = CorridorMission("two").mission;
  store->CreateMission(m);
  const double t = CorridorMission("two").poses.front().t + 1;
  const std::vector<maps::Track> first = {{"p", {{t, 1.0, 2.0}, {t + 1, 1.5, 2.0}}}};
  store->AddTracks("two", first);
  store->AddTracks("two", first);  // a retry
  const std::vector<maps::Track> other = {
      {"p", {{t + 2, 2.0, 2.0}}}, {"q", {{t, 5.0, 5.0}}}, {"p", {{t, 9.0, 9.0}}}};
  EXPECT_THROW(store->AddTracks("two", other), Conflict);
  EXPECT_EQ(store->GetMissionSummary("two").track_point_count, 2);  // nothing of the refused call
  EXPECT_EQ(store->GetMissionSummary("two").track_count, 1);
}

TEST_F(MapStoreTest, IncrementalIngestEqualsImportAndIgnoresResentData) {
  auto store = Open();
  store->CreateSite(Rome());
  const maps::MissionData data = CorridorMission("live");
  maps::Mission m = data.mission;
  store->CreateMission(m);
  store->CreateMission(m);  // idempotent
  store->AddPoses("live", data.poses);
  // Track "a" arrives in two halves, and the second half is sent twice.
  maps::Track first{"a", {data.tracks[0].points.begin(), data.tracks[0].points.begin() + 20}};
  maps::Track second{"a", {data.tracks[0].points.begin() + 19, data.tracks[0].points.end()}};
  store->AddTracks("live", std::vector<maps::Track>{first});
  store->AddTracks("live", std::vector<maps::Track>{second, data.tracks[1]});
  store->AddTracks("live", std::vector<maps::Track>{second});
  store->AddDirtObservations("live", data.dirt);
  store->AddDirtObservations("live", data.dirt);
  store->EndMission("live");
  EXPECT_THROW(store->AddPoses("live", data.poses), Conflict);
  const MissionSummary summary = store->GetMissionSummary("live");
  EXPECT_EQ(summary.track_count, 2);
  EXPECT_EQ(summary.track_point_count, 102);
  EXPECT_EQ(summary.pose_count, 601);
  EXPECT_EQ(summary.dirt_observation_count, 6);
  EXPECT_TRUE(summary.mission.ended);
  EXPECT_DOUBLE_EQ(*summary.mission.end_t, data.poses.back().t);

  store->ImportMission(CorridorMission("batch", 1));
  for (maps::LayerName layer : {maps::LayerName::kPasses, maps::LayerName::kPersonSeconds,
                                maps::LayerName::kObservedSeconds, maps::LayerName::kDirt}) {
    EXPECT_DOUBLE_EQ((store->QueryLayer("mall", layer, LayerSelector::Mission("live"))).SumKnown(),
                     (store->QueryLayer("mall", layer, LayerSelector::Mission("batch"))).SumKnown())
        << ToString(layer);
  }
}

TEST_F(MapStoreTest, DirtIsMedianFilteredPerMissionAndCountedPerSlot) {
  auto store = Open();
  store->CreateSite(Rome());
  store->ImportMission(CorridorMission("m1"));
  maps::MissionData clean = CorridorMission("m2");
  for (auto& o : clean.dirt) o.dirty = false;
  store->ImportMission(clean);
  const geometry::GridGeometry g(0.2);
  const geometry::CellIndex spot = g.CellOf({2.05, 2.05}), highlight = g.CellOf({2.25, 2.05});
  const maps::TiledLayer m1 =
      store->QueryLayer("mall", maps::LayerName::kDirt, LayerSelector::Mission("m1"));
  EXPECT_EQ(m1.Get(spot), 1.0);
  EXPECT_EQ(m1.Get(highlight), 0.0);
  EXPECT_TRUE(std::isnan(m1.Get(g.CellOf({0, 0}))));
  const maps::TiledLayer score =
      store->QueryLayer("mall", maps::LayerName::kDirtScore, LayerSelector::Mission("m1"));
  EXPECT_EQ(score.Get(highlight), 1.0);
  const maps::TiledLayer frequency =
      store->QueryLayer("mall", maps::LayerName::kDirt, LayerSelector::Slot(mon10_));
  EXPECT_DOUBLE_EQ(frequency.Get(spot), 0.5);  // dirty in one of two missions
  EXPECT_DOUBLE_EQ(frequency.Get(highlight), 0.0);
  EXPECT_DOUBLE_EQ(
      store->QueryLayer("mall", maps::LayerName::kDirtObserved, LayerSelector::Slot(mon10_))
          .Get(spot),
      2.0);
  EXPECT_THROW(store->QueryLayer("mall", maps::LayerName::kDirtScore, LayerSelector::Slot(mon10_)),
               InvalidInput);
}

TEST_F(MapStoreTest, WithoutPosesTheTrackBoundingBoxIsObservedForTheMission) {
  auto store = Open();
  store->CreateSite(Rome());
  maps::MissionData data = CorridorMission("m1");
  data.poses.clear();
  data.mission.start_t = ParseRfc3339("2026-12-07T09:00:00Z").value();
  data.mission.end_t = ParseRfc3339("2026-12-07T09:30:00Z").value();
  store->ImportMission(data);
  const maps::TiledLayer observed =
      store->QueryLayer("mall", maps::LayerName::kObservedSeconds, LayerSelector::Slot(mon10_));
  const geometry::GridGeometry g(0.2);
  EXPECT_DOUBLE_EQ(observed.Get(g.CellOf({-4.9, 1.05})), 1800.0);
  EXPECT_DOUBLE_EQ(observed.Get(g.CellOf({5.0, 1.05})), 1800.0);
  EXPECT_TRUE(std::isnan(observed.Get(g.CellOf({0.0, 0.0}))));  // outside the box (y)
}

TEST_F(MapStoreTest, DataSurvivesReopenAndSchemaIsVersioned) {
  {
    auto store = Open();
    store->CreateSite(Rome());
    store->ImportMission(CorridorMission("m1"));
    store->PutZone("mall", {"entrance", {{0, 0}, {4, 0}, {4, 3}, {0, 3}}});
  }
  {
    auto store = Open();
    EXPECT_NEAR(
        (store->QueryLayer("mall", maps::LayerName::kPersonSeconds, LayerSelector::Slot(mon10_)))
            .SumKnown(),
        40.0, 1e-9);
    ASSERT_EQ(store->ListZones("mall").size(), 1u);
    EXPECT_EQ(store->ListZones("mall")[0].polygon[2], (geometry::Position{4, 3}));
    EXPECT_EQ(store->IntegrityCheck(), "ok");
  }
  // A store written by a newer cleanmap is refused with a clear message.
  if (db_.postgres()) {
    PostgresDb(config_.path, {}).Exec("UPDATE cleanmap_schema SET version = 99");
  } else {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(config_.path.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, "PRAGMA user_version=99", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(raw);
  }
  try {
    Open();
    FAIL() << "expected StorageError";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("has schema version 99"), std::string::npos) << e.what();
  }
}

// Retention (docs/privacy.md): the trajectories and detections of missions that ended before the
// cut-off go; what the layers learnt from them stays, and such a mission is not computed again
// from what is left.
TEST_F(MapStoreTest, RetentionDeletesTrajectoriesAndDetectionsButKeepsTheLayers) {
  auto store = Open();
  store->CreateSite(Rome());
  maps::MissionData m1 = CorridorMission("m1");
  const double t0 = m1.poses.front().t;
  m1.detections["lidar"] = {{t0 + 100, -5.0, 1.05}, {t0 + 101, -4.5, 1.05}};
  store->ImportMission(m1);
  store->ImportMission(CorridorMission("m2", 1));
  store->PutZone("mall", {"corridor", {{-6, 0}, {6, 0}, {6, 2}, {0, 2}}});
  const auto person_seconds = [&](const LayerSelector& which) {
    return store->QueryLayer("mall", maps::LayerName::kPersonSeconds, which).SumKnown();
  };
  const double slot = person_seconds(LayerSelector::Slot(mon10_));
  const double of_m1 = person_seconds(LayerSelector::Mission("m1"));
  ASSERT_GT(of_m1, 0);

  EXPECT_EQ(store->DeleteRawData(t0 + 3600), 1);  // m1 ended before; m2 a week later
  const MissionSummary gone = store->GetMissionSummary("m1");
  EXPECT_EQ(gone.track_count, 0);
  EXPECT_EQ(gone.detection_count, 0);
  ASSERT_TRUE(gone.raw_deleted_at);
  EXPECT_EQ(store->ReadMissionPoses("m1").size(), 601u);  // the robot's own path stays
  EXPECT_EQ(store->GetMissionSummary("m2").track_count, 2);
  EXPECT_DOUBLE_EQ(person_seconds(LayerSelector::Slot(mon10_)), slot);
  EXPECT_DOUBLE_EQ(person_seconds(LayerSelector::Mission("m1")), of_m1);
  EXPECT_EQ(store->DeleteRawData(t0 + 3600), 0);  // once
  // Nothing is computed again from what is left: ending it again is refused, a zone put after
  // still counts what it saw, and a re-import brings it back whole.
  EXPECT_THROW(store->EndMission("m1"), Conflict);
  store->PutZone("mall", {"corridor", {{-6, 0}, {6, 0}, {6, 2}, {-6, 2}}});
  EXPECT_DOUBLE_EQ(person_seconds(LayerSelector::Mission("m1")), of_m1);
  store->ImportMission(m1);
  EXPECT_FALSE(store->GetMissionSummary("m1").raw_deleted_at);
  EXPECT_EQ(store->GetMissionSummary("m1").track_count, 2);
  EXPECT_DOUBLE_EQ(person_seconds(LayerSelector::Slot(mon10_)), slot);
}

TEST_F(SqliteFileTest, OldSchemaIsMigratedKeepingItsData) {
  {
    SqliteDb db(config_.path, SqliteOptions{});
    MigrateSchema(db, 1);
    db.Exec(
        "INSERT INTO sites(id, name, timezone, cell_size, slot_minutes, created_at) "
        "VALUES('old', 'Old site', 'UTC', 0.5, 30, 0)");
  }
  auto store = Open();
  const maps::Site old = store->GetSite("old");
  EXPECT_EQ(old.name, "Old site");
  EXPECT_EQ(old.slot_minutes, 30);
  EXPECT_EQ(store->DataVersion("old"), 0);
  store->CreateToken({"robot-1", "robot", std::string(32, 'h'), 0, false, "", {}});
  EXPECT_EQ(store->ListTokens().size(), 1u);
}

TEST_F(MapStoreTest, TokensAreUniqueAndRevocable) {
  auto store = Open();
  store->CreateToken({"tablet", "viewer", std::string(32, 'a'), 0, false, "", {}});
  EXPECT_THROW(store->CreateToken({"tablet", "viewer", std::string(32, 'b'), 0, false, "", {}}),
               Conflict);
  EXPECT_THROW(store->CreateToken({"x", "admin", std::string(32, 'c'), 0, false, "", {}}),
               InvalidInput);
  EXPECT_TRUE(store->RevokeToken("tablet"));
  EXPECT_FALSE(store->RevokeToken("tablet"));
  const auto tokens = store->ListTokens();
  ASSERT_EQ(tokens.size(), 1u);
  EXPECT_TRUE(tokens[0].revoked);
  EXPECT_EQ(tokens[0].hash, std::string(32, 'a'));
}

TEST_F(MapStoreTest, InputThatWouldAskForUnboundedWorkIsRefused) {
  auto store = Open();
  store->CreateSite(Rome());
  maps::MissionData long_mission = CorridorMission("long");
  long_mission.mission.start_t = ParseRfc3339("2026-12-01T00:00:00Z").value();
  long_mission.mission.end_t = ParseRfc3339("2026-12-05T00:00:00Z").value();
  EXPECT_THROW(store->ImportMission(long_mission), InvalidInput);  // 96 h
  maps::MissionData spread = CorridorMission("spread");
  spread.poses.clear();
  spread.tracks = {{"a", {{1796634000, 0, 0}}}, {"b", {{1796634001, 900, 900}}}};
  EXPECT_THROW(store->ImportMission(spread), InvalidInput);  // a 4500 x 4500-cell box
  maps::MissionData far = CorridorMission("far");
  far.poses[3].x = 5e5;
  EXPECT_THROW(store->ImportMission(far), InvalidInput);
  EXPECT_FALSE(store->FindMission("long") || store->FindMission("spread") ||
               store->FindMission("far"));
}

TEST_F(MapStoreTest, DifferentBatchesWithTheSameTimesAreBothKept) {
  auto store = Open();
  store->CreateSite(Rome());
  store->CreateMission({"m", "mall", "r", std::nullopt, std::nullopt, false});
  store->AddDirtObservations("m", std::vector<maps::DirtObservation>{{5, 1, 1, 1, true}});
  store->AddDirtObservations("m", std::vector<maps::DirtObservation>{{5, 2, 2, 1, true}});
  store->AddDirtObservations("m",
                             std::vector<maps::DirtObservation>{{5, 2, 2, 1, true}});  // resent
  EXPECT_EQ(store->GetMissionSummary("m").dirt_observation_count, 2);
}

// A mission started in 1900, or a pose in 2100 or a detection in 9000 sent to a mission of
// today, once made /end fail for good. Now the write that would do it is refused whole, and the
// mission still ends.
TEST_F(MapStoreTest, FarAwaySamplesAreRefusedSoEveryMissionCanEnd) {
  auto store = Open();
  store->CreateSite(Rome());
  const double t0 = 1796634000;  // 2026-12-08
  EXPECT_THROW(store->CreateMission({"old", "mall", "r", -2208988800.0, std::nullopt, false}),
               InvalidInput);
  store->CreateMission({"m", "mall", "r", t0, std::nullopt, false});
  store->AddPoses("m", std::vector<maps::Pose>{{t0 + 10, 1, 2, 0}});
  const double year = 365.25 * 86400;
  EXPECT_THROW(
      store->AddPoses("m", std::vector<maps::Pose>{{t0 + 20, 1, 2, 0}, {t0 + 74 * year, 1, 2, 0}}),
      InvalidInput);
  EXPECT_THROW(store->AddDetections(
                   "m", "lidar", std::vector<maps::Detection>{{t0 + 7000 * year, 1, 2, 0.9, 0.8}}),
               InvalidInput);
  EXPECT_THROW(store->AddDirtObservations(
                   "m", std::vector<maps::DirtObservation>{{t0 - 3 * 86400, 2, 2, 1, true}}),
               InvalidInput);
  store->AddPoses("m", std::vector<maps::Pose>{{t0 + 47 * 3600, 1, 2, 0}});  // within 48 h
  EXPECT_EQ(store->ReadMissionPoses("m").size(), 2u);
  EXPECT_TRUE(store->ReadDetections("m", "lidar").empty());
  store->EndMission("m");
  EXPECT_TRUE(store->FindMission("m")->ended);
}

// Names end up in URLs, listings and CSV: "." and ".." are not ids, a zone's name holds no '/'
// (it could not be deleted by its URL), a token's no comma or newline (it would forge lines in
// `token list`), and names have a length limit.
TEST_F(MapStoreTest, NamesCannotForgeLinesOrPaths) {
  auto store = Open();
  for (const char* id : {".", ".."}) {
    maps::Site site = Rome();
    site.id = id;
    EXPECT_THROW(store->CreateSite(site), InvalidInput) << id;
  }
  maps::Site long_name = Rome();
  long_name.name = std::string(3 << 20, 'x');
  EXPECT_THROW(store->CreateSite(long_name), InvalidInput);
  store->CreateSite(Rome());
  EXPECT_THROW(store->PutZone("mall", {"a/b", {{0, 0}, {1, 0}, {0, 1}}}), InvalidInput);
  EXPECT_THROW(store->PutZone("mall", {"a\nb", {{0, 0}, {1, 0}, {0, 1}}}), InvalidInput);
  const std::string hash(32, 'h');
  EXPECT_THROW(store->CreateToken({"robot,operator", "robot", hash, 0, false, "", {}}),
               InvalidInput);
  EXPECT_THROW(store->CreateToken({"robot\nadmin,operator", "robot", hash, 0, false, "", {}}),
               InvalidInput);
  EXPECT_THROW(
      store->CreateMission({"m", "mall", std::string(65, 'r'), std::nullopt, std::nullopt, false}),
      InvalidInput);
  store->PutZone("mall", {"aisle 3 (north)", {{0, 0}, {1, 0}, {0, 1}}});
  store->CreateToken({"robot-7 north", "robot", hash, 0, false, "", {}});
  EXPECT_EQ(store->ListZones("mall").size(), 1u);
  // A NUL inside a track id or detector name (JSON "\u0000") is refused on both backends;
  // PostgreSQL's text would have ended there and merged "p\0x" into track "p".
  store->CreateMission({"m", "mall", "r", std::nullopt, std::nullopt, false});
  const maps::Track with_nul{std::string("p\0x", 3), {{1.0, 0, 0}, {2.0, 1, 0}}};
  EXPECT_THROW(store->AddTracks("m", std::span(&with_nul, 1)), InvalidInput);
  const maps::Detection d{1.0, 0, 0, 1.0, 0.9};
  EXPECT_THROW(store->AddDetections("m", std::string("lidar\0", 6), std::span(&d, 1)),
               InvalidInput);
  EXPECT_TRUE(store->ReadMissionTracks("m").empty());
}

TEST_F(MapStoreTest, DetectionsAreKeptPerDetectorAndDeduplicated) {
  auto store = Open();
  store->CreateSite(Rome());
  store->CreateMission({"live", "mall", "r", std::nullopt, std::nullopt, false});
  const std::vector<maps::Detection> frame = {{10.0, 1.0, 2.0, 0.9, 0.8},
                                              {10.0, 4.0, 2.0, 0.8, 0.75}};
  store->AddDetections("live", "lidar", frame);
  store->AddDetections("live", "lidar", frame);  // re-sent
  store->AddDetections("live", "legs", std::vector<maps::Detection>{{10.1, 1.0, 2.1, 0.1, 1.0}});
  EXPECT_EQ(store->ReadDetections("live", "lidar").size(), 2u);
  EXPECT_EQ(store->ReadDetections("live", "legs").size(), 1u);
  EXPECT_THROW(
      store->AddDetections("live", "lidar", std::vector<maps::Detection>{{1, 0, 0, 0, 1.5}}),
      InvalidInput);
  store->EndMission("live");
  EXPECT_THROW(store->AddDetections("live", "lidar", frame), Conflict);
}

TEST_F(SqliteFileTest, DetectionsKeepTheirSensorPoseAndV3ChunksStillRead) {
  const double v4[8] = {103.0, 1.7, 2.5, 0.9, 0.9, NAN, NAN, NAN};  // before appearances
  {
    SqliteDb db(config_.path, SqliteOptions{});
    MigrateSchema(db, 3);
    db.Exec(
        "INSERT INTO sites(id, name, timezone, cell_size, slot_minutes, created_at) "
        "VALUES('old', 'Old', 'UTC', 0.2, 60, 0);"
        "INSERT INTO missions(id, site_id, robot, ended) VALUES('m', 'old', 'r', 0)");
    // One schema-3 chunk: a single (t, x, y, z, p) record.
    std::string blob(5 * sizeof(double), '\0');
    const double v3[5] = {100.0, 1.5, 2.5, 0.9, 0.8};
    std::memcpy(blob.data(), v3, sizeof(v3));
    Statement s = db.Prepare(
        "INSERT INTO detection_chunks(mission_id, detector, first_t, last_t, count, digest, "
        "data) VALUES('m', 'lidar', 100, 100, 1, 7, ?)");
    s.BindBlob(1, blob).Run();
  }
  auto store = Open();
  {  // and one chunk as the store wrote them before detections carried an appearance
    SqliteDb db(config_.path, SqliteOptions{});
    std::string blob4(sizeof(v4), '\0');
    std::memcpy(blob4.data(), v4, sizeof(v4));
    Statement s4 = db.Prepare(
        "INSERT INTO detection_chunks(mission_id, detector, first_t, last_t, count, digest, "
        "data, record_fields) VALUES('m', 'lidar', 103, 103, 1, 8, ?, 8)");
    s4.BindBlob(1, blob4).Run();
  }
  maps::Detection polar{101.0, 3.0, 4.0, 0.0, 1.0};
  polar.sensor_x = 1.0, polar.sensor_y = 2.0, polar.sensor_yaw = 0.5;
  store->AddDetections("m", "legs", std::vector<maps::Detection>{polar});
  maps::Detection seen{102.0, 1.6, 2.5, 0.9, 0.7};
  seen.height = 1.74, seen.legs_reflectivity = 12.5, seen.torso_reflectivity = 61.0;
  store->AddDetections("m", "lidar", std::vector<maps::Detection>{seen});
  const auto lidar = store->ReadDetections("m", "lidar");
  ASSERT_EQ(lidar.size(), 3u);
  EXPECT_EQ(lidar[0].x, 1.5);
  EXPECT_FALSE(lidar[0].has_sensor());
  EXPECT_TRUE(std::isnan(lidar[0].torso_reflectivity));
  EXPECT_EQ(lidar[1].height, 1.74);
  EXPECT_EQ(lidar[1].torso_reflectivity, 61.0);
  EXPECT_EQ(lidar[2].x, 1.7);
  EXPECT_TRUE(std::isnan(lidar[2].height));
  seen.torso_reflectivity = -3.0;
  EXPECT_THROW(store->AddDetections("m", "lidar", std::vector<maps::Detection>{seen}),
               InvalidInput);
  const auto legs = store->ReadDetections("m", "legs");
  ASSERT_EQ(legs.size(), 1u);
  EXPECT_TRUE(legs[0].has_sensor());
  EXPECT_EQ(legs[0].sensor_yaw, 0.5);
  EXPECT_EQ(store->ListDetectors("m"), (std::vector<std::string>{"legs", "lidar"}));
  maps::Detection half = polar;
  half.sensor_yaw = std::nan("");
  EXPECT_THROW(store->AddDetections("m", "legs", std::vector<maps::Detection>{half}), InvalidInput);
}

TEST_F(MapStoreTest, EndingAMissionWithTrackerTracksCountsThemOnce) {
  auto store = Open();
  store->CreateSite(Rome());
  store->CreateMission({"m", "mall", "r", std::nullopt, std::nullopt, false});
  const double t0 = ParseRfc3339("2026-12-01T10:00:00Z").value();
  const std::vector<maps::Pose> poses = {{t0, 0, 0, 0}, {t0 + 20, 1, 0, 0}};
  store->AddPoses("m", poses);
  const std::vector<maps::Track> tracks = {{"tracker-1", {{t0, 0, 1}, {t0 + 10, 5, 1}}}};
  store->EndMission("m", std::nullopt, tracks);
  store->EndMission("m", std::nullopt, tracks);  // a retried end
  const auto summary = store->GetMissionSummary("m");
  EXPECT_EQ(summary.track_count, 1);
  EXPECT_EQ(summary.track_point_count, 2);
  EXPECT_TRUE(summary.mission.ended);
}

TEST_F(MapStoreTest, FloorFramesStoreCellsObjectsAndPoseTogether) {
  auto store = Open();
  store->CreateSite(Rome());
  store->CreateMission({"m", "mall", "r", std::nullopt, std::nullopt, false});
  const double t0 = ParseRfc3339("2026-12-01T10:00:00Z").value();
  for (int f = 0; f < 3; ++f) {
    const double t = t0 + f;
    // Cell (5, 5) dirty in frames 0 and 2, cell (6, 5) dirty only in frame 1.
    const std::vector<maps::DirtObservation> cells = {{t, 1.1, 1.1, 20, f != 1},
                                                      {t, 1.3, 1.1, 20, f == 1}};
    const std::vector<maps::FloorObjectSighting> objects = {{t, 1.5, 1.0, 0.1, 0.12, 0.02}};
    store->AddFloorFrame("m", {t, 0.0, 1.0, 0.0}, cells, objects);
  }
  const auto summary = store->GetMissionSummary("m");
  EXPECT_EQ(summary.pose_count, 3);
  EXPECT_EQ(summary.dirt_observation_count, 6);
  EXPECT_EQ(summary.floor_object_count, 3);
  EXPECT_EQ(store->ReadFloorObjects("m")[0].height, 0.02);
  store->EndMission("m");
  const maps::TiledLayer dirt = store->ReadMissionLayer("m", maps::StoredLayer::kDirtState);
  EXPECT_EQ(dirt.Get({5, 5}), 1.0f);  // 2 of 3: the median says dirty
  EXPECT_EQ(dirt.Get({6, 5}), 0.0f);  // 1 of 3: clean
  const std::vector<maps::FloorObjectSighting> bad = {{t0, 1, 1, -1, 0, 0}};
  store->CreateMission({"m2", "mall", "r", std::nullopt, std::nullopt, false});
  EXPECT_THROW(store->AddFloorFrame("m2", {t0, 0, 0, 0}, {}, bad), InvalidInput);
  EXPECT_EQ(store->GetMissionSummary("m2").pose_count, 0);  // nothing of it stored
}

// Floor images are dropped unless the site opts in; one that does keeps them, byte for byte, for
// floor_image_days after they were taken, and loses them when its time is shortened or is up.
TEST_F(MapStoreTest, FloorImagesAreKeptOnlyWhereTheSiteOptsInAndOnlyForItsDays) {
  const double t0 = ParseRfc3339("2026-12-01T10:00:00Z").value();
  auto clock = std::make_shared<FakeClock>(t0 + 60);
  config_.clock = clock;
  auto store = Open();
  maps::Site keeps = Rome();
  keeps.id = "keeps";
  keeps.floor_image_days = 7;
  store->CreateSite(Rome());  // keeps none, as every site by default
  store->CreateSite(keeps);
  EXPECT_EQ(store->GetSite("keeps").floor_image_days, 7);
  store->CreateMission({"at-mall", "mall", "r", std::nullopt, std::nullopt, false});
  store->CreateMission({"at-keeps", "keeps", "r", std::nullopt, std::nullopt, false});
  for (int f = 0; f < 3; ++f) {
    const maps::Pose pose{t0 + f, 0.5 * f, 1.0, 0.25};
    const std::vector<maps::DirtObservation> cells = {{pose.t, 1.1, 1.1, 20, true}};
    const maps::FloorImage image{pose, "colour png " + std::to_string(f), std::string(9, '\0')};
    store->AddFloorFrame("at-mall", pose, cells, {}, &image);
    store->AddFloorFrame("at-keeps", pose, cells, {}, &image);
    store->AddFloorFrame("at-keeps", pose, cells, {}, &image);  // a retry is kept once
  }
  EXPECT_TRUE(store->ListFloorImages("mall").empty());
  const auto kept = store->ListFloorImages("keeps");
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[1].mission_id, "at-keeps");
  EXPECT_EQ(kept[1].pose.t, t0 + 1);
  EXPECT_EQ(kept[1].pose.x, 0.5);
  EXPECT_EQ(kept[1].depth_bytes, 9);
  EXPECT_EQ(store->ReadFloorImage("keeps", kept[2].id, FloorImagePart::kColor), "colour png 2");
  EXPECT_EQ(store->ReadFloorImage("keeps", kept[2].id, FloorImagePart::kDepth),
            std::string(9, '\0'));
  EXPECT_FALSE(store->ReadFloorImage("mall", kept[2].id, FloorImagePart::kColor));  // not its
  EXPECT_EQ(store->ListFloorImages("keeps", std::string("at-mall")).size(), 0u);
  EXPECT_EQ(store->ListFloorImages("keeps", std::nullopt, kept[0].id, 1)[0].id, kept[1].id);
  EXPECT_TRUE(store->DeleteFloorImage("keeps", kept[0].id));
  EXPECT_FALSE(store->DeleteFloorImage("keeps", kept[0].id));
  const maps::FloorImage no_depth{{t0 + 5, 0, 0, 0}, "png", ""};
  EXPECT_THROW(store->AddFloorFrame("at-keeps", no_depth.pose, {}, {}, &no_depth), InvalidInput);

  clock->Advance(7 * 86400.0 - 60 + 1.5);  // frame 1 is 7 days and half a second old
  EXPECT_EQ(store->DeleteExpiredFloorImages(), 1);
  EXPECT_EQ(store->ListFloorImages("keeps").size(), 1u);
  keeps.floor_image_days = 0;  // the site stops keeping them: the last one goes at once
  store->UpdateSite(keeps);
  EXPECT_TRUE(store->ListFloorImages("keeps").empty());
  EXPECT_EQ(store->GetMissionSummary("at-keeps").dirt_observation_count, 3);  // the dirt stays
  keeps.floor_image_days = -1;
  EXPECT_THROW(store->UpdateSite(keeps), InvalidInput);
}

// An imported mission's floor images replace those it had, where its site keeps them.
TEST_F(MapStoreTest, ImportedFloorImagesReplaceTheMissionsOwn) {
  maps::Site keeps = Rome();
  keeps.floor_image_days = 3650;
  auto store = Open();
  store->CreateSite(keeps);
  maps::MissionData data = CorridorMission("m1");
  const double t = data.poses.front().t;
  data.floor_images = {{{t, 0, 0, 0}, "a", "b"}, {{t + 1, 0, 0, 0}, "c", "d"}};
  store->ImportMission(data);
  data.floor_images.pop_back();
  store->ImportMission(data);
  const auto kept = store->ListFloorImages("mall");
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(store->ReadFloorImage("mall", kept[0].id, FloorImagePart::kDepth), "b");
}

// Dirt observations keep the pixels each frame judged, and chunks stored before they did (schema
// 6: five fields a record) still read, one vote each.
TEST_F(SqliteFileTest, DirtVotesKeepTheirWeightAndSchema6ChunksStillRead) {
  const double t0 = ParseRfc3339("2026-12-01T10:00:00Z").value();
  {
    SqliteDb db(config_.path, SqliteOptions{});
    MigrateSchema(db, 6);
    db.Exec(
        "INSERT INTO sites(id, name, timezone, cell_size, slot_minutes, created_at) "
        "VALUES('old', 'Old', 'UTC', 0.2, 60, 0);"
        "INSERT INTO missions(id, site_id, robot, ended) VALUES('m', 'old', 'r', 0)");
    // Cell (5, 5): dirty, then clean: a tie of equal votes, clean.
    const double v6[10] = {t0, 1.1, 1.1, 20, 1, t0 + 1, 1.1, 1.1, 2, 0};
    std::string blob(sizeof(v6), '\0');
    std::memcpy(blob.data(), v6, sizeof(v6));
    Statement s = db.Prepare(
        "INSERT INTO dirt_chunks(mission_id, first_t, last_t, count, digest, data) "
        "VALUES('m', ?, ?, 2, 9, ?)");
    s.Bind(1, t0).Bind(2, t0 + 1).BindBlob(3, blob).Run();
  }
  auto store = Open();
  // Cell (6, 5): the same tie in frames, but the dirty view judged four times the pixels.
  store->AddDirtObservations("m",
                             std::vector<maps::DirtObservation>{{t0, 1.3, 1.1, 20, true, 800},
                                                                {t0 + 1, 1.3, 1.1, 2, false, 200}});
  EXPECT_THROW(store->AddDirtObservations(
                   "m", std::vector<maps::DirtObservation>{{t0, 1.5, 1.1, 20, true, 0}}),
               InvalidInput);
  store->EndMission("m");
  const maps::TiledLayer dirt = store->ReadMissionLayer("m", maps::StoredLayer::kDirtState);
  EXPECT_EQ(dirt.Get({5, 5}), 0.0f);
  EXPECT_EQ(dirt.Get({6, 5}), 1.0f);
}

// Schema 8 -> 9 rebuilds the tokens table for feed tokens: every token, its scopes and its
// revocation survive, and a feed token (one site) can be stored after it.
TEST_F(SqliteFileTest, TokensSurviveTheRebuildThatAllowsFeedTokens) {
  {
    SqliteDb db(config_.path, SqliteOptions{});
    MigrateSchema(db, 8);
    db.Exec(
        "INSERT INTO tokens(name, role, hash, created_at, revoked_at, robot, sites) VALUES"
        "('north', 'robot', x'01', 1, NULL, 'north-1', 'shop'),"
        "('old', 'viewer', x'02', 2, 3, NULL, NULL)");
  }
  auto store = Open();
  const auto tokens = store->ListTokens();
  ASSERT_EQ(tokens.size(), 2u);
  EXPECT_EQ(tokens[0].name, "north");
  EXPECT_EQ(tokens[0].robot, "north-1");
  EXPECT_EQ(tokens[0].sites, std::vector<std::string>{"shop"});
  EXPECT_TRUE(tokens[1].revoked);
  store->CreateToken({"wall", "feed", std::string(32, 'f'), 0, false, "", {"shop"}});
  EXPECT_EQ(store->ListTokens().size(), 3u);
  EXPECT_THROW(store->CreateToken({"loose", "feed", std::string(32, 'g'), 0, false, "", {}}),
               InvalidInput);
}

// Schema 9 -> 10 adds a site's opening hours: a site made before has none (not known), and they
// can be set, changed and cleared afterwards; the site's data version moves each time, since
// the presence models follow them, and nothing else of the site can change.
TEST_F(SqliteFileTest, OpeningHoursAreAddedToOldSitesAndChangeWithTheDataVersion) {
  {
    SqliteDb db(config_.path, SqliteOptions{});
    MigrateSchema(db, 9);
    db.Exec(
        "INSERT INTO sites(id, name, timezone, cell_size, slot_minutes, created_at) VALUES"
        "('shop', 'Shop', 'Europe/Rome', 0.2, 60, 1)");
  }
  auto store = Open();
  maps::Site site = store->GetSite("shop");
  EXPECT_FALSE(site.opening_hours.has_value());
  const int64_t before = store->DataVersion("shop");
  site.opening_hours = maps::ParseWeeklyHours({"mon-sat 08:00-21:00", "sun 09:00-13:00"});
  site.name = "Corner shop";
  store->UpdateSite(site);
  EXPECT_GT(store->DataVersion("shop"), before);
  auto reopened = Open();
  const maps::Site stored = reopened->GetSite("shop");
  EXPECT_EQ(stored.name, "Corner shop");
  ASSERT_TRUE(stored.opening_hours.has_value());
  EXPECT_EQ(*stored.opening_hours, *site.opening_hours);
  EXPECT_EQ(reopened->ListSites().at(0).opening_hours, site.opening_hours);
  site.opening_hours.reset();
  reopened->UpdateSite(site);
  EXPECT_FALSE(reopened->GetSite("shop").opening_hours.has_value());
  site.opening_hours = maps::WeeklyHours{};  // closed all week: not opening hours
  EXPECT_THROW(reopened->UpdateSite(site), InvalidInput);
  site.opening_hours.reset();
  site.cell_size = 0.1;
  EXPECT_THROW(reopened->UpdateSite(site), Conflict);
  site.cell_size = 0.2;
  site.id = "elsewhere";
  EXPECT_THROW(reopened->UpdateSite(site), NotFound);
  // A site created with opening hours keeps them.
  maps::Site street{"street", "Street", "UTC",
                    0.2,      60,       maps::ParseWeeklyHours({"mon-sun 05:00-23:00"})};
  reopened->CreateSite(street);
  EXPECT_EQ(reopened->GetSite("street").opening_hours, street.opening_hours);
}

TEST_F(SqliteFileTest, StaticMapsKeepTheirColumnCountsAndOldOnesHaveNone) {
  {
    SqliteDb db(config_.path, SqliteOptions{});
    MigrateSchema(db, 10);
    db.Exec(
        "INSERT INTO sites(id, name, timezone, cell_size, slot_minutes, created_at) VALUES"
        "('shop', 'Shop', 'Europe/Rome', 0.2, 60, 1);"
        "INSERT INTO static_maps(site_id, cell_size, i0, j0, width, height, cells, octree, "
        "updated_at) VALUES('shop', 0.2, 0, 0, 1, 1, x'64', x'', 1)");
  }
  auto store = Open();
  const auto old = store->GetStaticMap("shop");
  ASSERT_TRUE(old);
  EXPECT_TRUE(old->column_counts.empty());
  EXPECT_EQ(old->cells, std::vector<int8_t>{100});
  maps::StaticMap map = *old;
  map.column_counts = std::string(2 * maps::kColumnCountBytes, '\x01');
  store->PutStaticMap("shop", map);
  EXPECT_EQ(Open()->GetStaticMap("shop")->column_counts, map.column_counts);
  map.column_counts.pop_back();
  EXPECT_THROW(store->PutStaticMap("shop", map), InvalidInput);
}

// What the zone's cells of the mission's own layers add up to (maps/zone_presence.h).
maps::ZonePresenceSums SumsFromLayers(MapStore& store, const std::string& mission,
                                      const maps::Zone& zone) {
  maps::ZonePresenceSums sums;
  maps::AddZonePresence(
      maps::ZoneCells(zone.polygon, geometry::GridGeometry(0.2)),
      store.QueryLayer("mall", maps::LayerName::kObservedSeconds, LayerSelector::Mission(mission)),
      store.QueryLayer("mall", maps::LayerName::kPersonSeconds, LayerSelector::Mission(mission)),
      &sums);
  return sums;
}

void ExpectSums(const std::vector<MissionZoneSums>& rows, size_t k, const std::string& mission,
                const maps::ZonePresenceSums& expected) {
  ASSERT_LT(k, rows.size());
  EXPECT_EQ(rows[k].mission_id, mission);
  EXPECT_EQ(rows[k].slot, 10);  // mon-10, the corridor missions' one slot
  EXPECT_EQ(rows[k].sums.observed_cells, expected.observed_cells);
  EXPECT_DOUBLE_EQ(rows[k].sums.observed_seconds, expected.observed_seconds);
  EXPECT_DOUBLE_EQ(rows[k].sums.presence, expected.presence);
}

// Per zone, each mission's share is kept as the mission is stored, replaced with it, and
// recomputed for a zone that is created or changed after the missions; a zone deleted has none.
TEST_F(MapStoreTest, ZoneSumsFollowTheMissionsAndTheZones) {
  auto store = Open();
  store->CreateSite(Rome());
  const maps::Zone corridor{"corridor", {{-6, 0}, {6, 0}, {6, 2}, {-6, 2}}};
  const maps::Zone away{"away", {{30, 30}, {32, 30}, {32, 32}}};  // nobody ever sees it
  store->PutZone("mall", corridor);
  store->PutZone("mall", away);
  store->ImportMission(CorridorMission("m1"));
  maps::MissionData shorter = CorridorMission("m2", 1);
  shorter.tracks.pop_back();
  store->ImportMission(shorter);
  auto sums = store->ReadZoneSums("mall");
  ASSERT_EQ(sums.size(), 1u);  // "away": no rows
  ExpectSums(sums["corridor"], 0, "m1", SumsFromLayers(*store, "m1", corridor));
  ExpectSums(sums["corridor"], 1, "m2", SumsFromLayers(*store, "m2", corridor));
  EXPECT_GT(sums["corridor"][0].sums.presence, 1.5 * sums["corridor"][1].sums.presence);
  store->ImportMission(CorridorMission("m2", 1));  // corrected: both people again
  sums = store->ReadZoneSums("mall");
  ASSERT_EQ(sums["corridor"].size(), 2u);
  EXPECT_DOUBLE_EQ(sums["corridor"][1].sums.presence, sums["corridor"][0].sums.presence);
  // Zones put after the missions: a new one, and the corridor cut to its left half.
  const maps::Zone left{"corridor", {{-6, 0}, {0, 0}, {0, 2}, {-6, 2}}};
  const maps::Zone all{"all", {{-20, -20}, {20, -20}, {20, 20}, {-20, 20}}};
  store->PutZone("mall", left);
  store->PutZone("mall", all);
  sums = store->ReadZoneSums("mall");
  ExpectSums(sums["corridor"], 1, "m2", SumsFromLayers(*store, "m2", left));
  ExpectSums(sums["all"], 0, "m1", SumsFromLayers(*store, "m1", all));
  EXPECT_LT(sums["corridor"][0].sums.observed_cells, sums["all"][0].sums.observed_cells);
  EXPECT_TRUE(store->DeleteZone("mall", "all"));
  EXPECT_EQ(store->ReadZoneSums("mall").count("all"), 0u);
}

// What a zone's slot sums must be: its share of the slot aggregates as stored.
maps::ZoneSlotSums SlotSumsFromLayers(MapStore& store, const maps::Zone& zone, int slot) {
  const auto cells = maps::ZoneCells(zone.polygon, geometry::GridGeometry(0.2));
  maps::ZoneSlotSums sums;
  maps::AddZonePresence(
      cells, store.ReadSlotLayer("mall", maps::StoredLayer::kObservedSeconds, slot),
      store.ReadSlotLayer("mall", maps::StoredLayer::kPersonSeconds, slot), &sums.presence);
  maps::AddZoneDirt(cells, store.ReadSlotLayer("mall", maps::StoredLayer::kDirtObserved, slot),
                    store.ReadSlotLayer("mall", maps::StoredLayer::kDirtDirty, slot), &sums);
  return sums;
}

void ExpectSlotSums(const maps::ZoneSlotSums& got, const maps::ZoneSlotSums& expected) {
  EXPECT_EQ(got.presence.observed_cells, expected.presence.observed_cells);
  EXPECT_NEAR(got.presence.observed_seconds, expected.presence.observed_seconds, 1e-6);
  EXPECT_NEAR(got.presence.presence, expected.presence.presence, 1e-9);
  EXPECT_EQ(got.dirt_observed_cells, expected.dirt_observed_cells);
  EXPECT_NEAR(got.dirt_frequency, expected.dirt_frequency, 1e-9);
}

// What a zone's moments must be: the sums of its rows' samples (open: every slot).
maps::PresenceMoments MomentsFromRows(const std::vector<MissionZoneSums>& rows,
                                      const maps::Zone& zone, const std::vector<bool>& open) {
  const int cells =
      static_cast<int>(maps::ZoneCells(zone.polygon, geometry::GridGeometry(0.2)).size());
  maps::PresenceMoments m(168);
  for (const MissionZoneSums& row : rows) {
    m.Add(maps::SampleOf(row.sums, cells, row.slot, row.t), maps::SlotIsOpen(open, row.slot));
  }
  return m;
}

void ExpectSameMoments(const maps::PresenceMoments& got, const maps::PresenceMoments& expected) {
  ASSERT_EQ(got.slot_count(), expected.slot_count());
  for (int f = 0; f < maps::PresenceMoments::kFolds; ++f) {
    const auto& a = got.fold(f);
    const auto& b = expected.fold(f);
    for (size_t i = 0; i < a.gram.size(); ++i)
      ASSERT_NEAR(a.gram[i], b.gram[i], 1e-6) << f << " " << i;
    for (size_t i = 0; i < a.slot_wy.size(); ++i)
      ASSERT_NEAR(a.slot_wy[i], b.slot_wy[i], 1e-6) << i;
    EXPECT_NEAR(a.open_samples, b.open_samples, 1e-9) << f;
    EXPECT_NEAR(a.open_yy, b.open_yy, 1e-6) << f;
  }
}

double OpenSamples(const maps::PresenceMoments& m) {
  double n = 0;
  for (int f = 0; f < maps::PresenceMoments::kFolds; ++f) n += m.fold(f).open_samples;
  return n;
}

// The zones' slot sums follow the aggregates, and their moments the rows, through missions
// stored, replaced, zones put after them and opening hours changed.
TEST_F(MapStoreTest, ZoneSlotSumsAndMomentsFollowMissionsZonesAndHours) {
  auto store = Open();
  store->CreateSite(Rome());
  const maps::Zone corridor{"corridor", {{-6, 0}, {6, 0}, {6, 2}, {-6, 2}}};
  store->PutZone("mall", corridor);
  store->ImportMission(CorridorMission("m1"));
  maps::MissionData shorter = CorridorMission("m2", 1);
  shorter.tracks.pop_back();
  store->ImportMission(shorter);
  store->ImportMission(CorridorMission("m2", 1));  // replaced
  const maps::Zone all{"all", {{-20, -20}, {20, -20}, {20, 20}, {-20, 20}}};
  store->PutZone("mall", all);  // after the missions
  auto slot_sums = store->ReadZoneSlotSums("mall");
  ASSERT_EQ(slot_sums["corridor"].size(), 1u);  // mon-10; it holds none of the dirt
  ASSERT_EQ(slot_sums["all"].size(), 2u);       // and the week's dirt
  for (const maps::Zone& zone : {corridor, all}) {
    ExpectSlotSums(slot_sums[zone.name][mon10_], SlotSumsFromLayers(*store, zone, mon10_));
  }
  EXPECT_GT(slot_sums["all"][mon10_].dirt_observed_cells, 0);
  EXPECT_EQ(slot_sums["all"][maps::kWholeWeekSlot].dirt_observed_cells,
            slot_sums["all"][mon10_].dirt_observed_cells);
  auto rows = store->ReadZoneSums("mall");
  auto moments = store->ReadZoneMoments("mall");
  ExpectSameMoments(moments.at("corridor"), MomentsFromRows(rows["corridor"], corridor, {}));
  ExpectSameMoments(moments.at("all"), MomentsFromRows(rows["all"], all, {}));
  EXPECT_EQ(OpenSamples(moments.at("corridor")), 2);
  // Closed on Mondays: FreMEn's sums lose the missions, the slot sums keep them.
  maps::Site hours = Rome();
  hours.opening_hours = maps::ParseWeeklyHours({"tue-sun 08:00-20:00"});
  store->UpdateSite(hours);
  const std::vector<bool> open = maps::OpenSlotsOf(hours);
  ASSERT_FALSE(maps::SlotIsOpen(open, mon10_));
  moments = store->ReadZoneMoments("mall");
  ExpectSameMoments(moments.at("corridor"), MomentsFromRows(rows["corridor"], corridor, open));
  EXPECT_EQ(OpenSamples(moments.at("corridor")), 0);
  EXPECT_TRUE(store->DeleteZone("mall", "all"));
  EXPECT_EQ(store->ReadZoneSlotSums("mall").count("all"), 0u);
  EXPECT_EQ(store->ReadZoneMoments("mall").count("all"), 0u);
}

// A file whose missions were stored before the sums existed: a read-only store computes them
// from the missions' layers, and the first writable open stores the same once.
TEST_F(SqliteFileTest, ZoneSumsOfMissionsStoredBeforeAreFilledOnce) {
  const maps::Zone corridor{"corridor", {{-6, 0}, {6, 0}, {6, 2}, {-6, 2}}};
  std::map<std::string, std::vector<MissionZoneSums>> kept;
  std::map<int, maps::ZoneSlotSums> kept_slot_sums;
  maps::PresenceMoments kept_moments;
  {
    SqliteDb db(config_.path, SqliteOptions{});
    MigrateSchema(db, 11);
    db.Exec(
        "INSERT INTO sites(id, name, timezone, cell_size, slot_minutes, created_at) VALUES"
        "('mall', 'Mall', 'Europe/Rome', 0.2, 60, 1)");
  }
  {
    auto store = Open();  // 11 -> 12 marks the site pending, and the open fills it (no missions)
    store->PutZone("mall", corridor);
    store->ImportMission(CorridorMission("m1"));
    kept = store->ReadZoneSums("mall");
    kept_slot_sums = store->ReadZoneSlotSums("mall").at("corridor");
    kept_moments = store->ReadZoneMoments("mall").at("corridor");
  }
  {
    SqliteDb db(config_.path, SqliteOptions{});  // as a schema 11 file would be after 11 -> 13
    db.Exec(
        "DELETE FROM zone_mission_sums; DELETE FROM zone_moments; DELETE FROM zone_slot_sums; "
        "INSERT INTO zone_sums_pending VALUES('mall')");
  }
  MapStoreConfig read_only = config_;
  read_only.read_only = true;
  {
    MapStore store(read_only);
    const auto computed = store.ReadZoneSums("mall");
    ASSERT_EQ(computed.at("corridor").size(), 1u);
    ExpectSums(computed.at("corridor"), 0, "m1", kept.at("corridor")[0].sums);
    EXPECT_EQ(computed.at("corridor")[0].t, kept.at("corridor")[0].t);
    ExpectSameMoments(store.ReadZoneMoments("mall").at("corridor"), kept_moments);
    const auto slot_sums = store.ReadZoneSlotSums("mall").at("corridor");
    ASSERT_EQ(slot_sums.size(), kept_slot_sums.size());
    ExpectSlotSums(slot_sums.at(mon10_), kept_slot_sums.at(mon10_));
  }
  auto writable = Open();
  const auto filled = writable->ReadZoneSums("mall");
  ExpectSums(filled.at("corridor"), 0, "m1", kept.at("corridor")[0].sums);
  ExpectSameMoments(writable->ReadZoneMoments("mall").at("corridor"), kept_moments);
  ExpectSlotSums(writable->ReadZoneSlotSums("mall").at("corridor").at(mon10_),
                 kept_slot_sums.at(mon10_));
  writable.reset();
  SqliteDb db(config_.path, SqliteOptions{});
  Statement pending = db.Prepare("SELECT count(*) FROM zone_sums_pending");
  ASSERT_TRUE(pending.Step());
  EXPECT_EQ(pending.ColumnInt(0), 0);
}

// A damaged chunk's sample count is any double: outside 1..2^24 (or NaN) it is a StorageError,
// never a conversion out of int's range (found by fuzz_stored_blobs).
TEST(RecordBlobTest, ADirtSampleCountOutOfRangeIsAStorageError) {
  for (const double samples : {1e300, -5.0, 0.0, std::nan("")}) {
    const double record[6] = {1e9, 1, 2, 3, 1, samples};
    std::string blob(sizeof(record), '\0');
    std::memcpy(blob.data(), record, sizeof(record));
    std::vector<maps::DirtObservation> out;
    EXPECT_THROW(UnpackRecords(blob, &out), StorageError) << samples;
  }
  const double good[6] = {1e9, 1, 2, 3, 1, 640};
  std::string blob(sizeof(good), '\0');
  std::memcpy(blob.data(), good, sizeof(good));
  std::vector<maps::DirtObservation> out;
  UnpackRecords(blob, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].samples, 640);
}

TEST_F(MapStoreTest, ModelsAreVersionedWithOneActive) {
  auto store = Open();
  EXPECT_FALSE(store->ActiveModel("lidar-person"));
  const int64_t v1 = store->AddModel({"lidar-person", 0, 0, "model 1", "range 1", "{}", false});
  const int64_t v2 = store->AddModel({"lidar-person", 0, 0, "model 2", "range 2", "", false});
  EXPECT_EQ(v1, 1);
  EXPECT_EQ(v2, 2);
  EXPECT_EQ(store->AddModel({"other", 0, 0, "m", "r", "{}", false}), 1);
  store->ActivateModel("lidar-person", v1);
  store->ActivateModel("lidar-person", v2);
  const auto active = store->ActiveModel("lidar-person");
  ASSERT_TRUE(active);
  EXPECT_EQ(active->version, 2);
  EXPECT_EQ(active->model, "model 2");
  EXPECT_EQ(active->metadata, "{}");
  EXPECT_THROW(store->ActivateModel("lidar-person", 9), NotFound);
  for (int k = 0; k < 5; ++k) store->AddModel({"lidar-person", 0, 0, "m", "r", "{}", false});
  // Keep the newest 3 and the active version 2.
  EXPECT_EQ(store->PruneModels("lidar-person", 3), 3);
  const auto listed = store->ListModels("lidar-person");
  ASSERT_EQ(listed.size(), 4u);
  EXPECT_EQ(listed[0].version, 7);
  EXPECT_TRUE(listed[0].model.empty());
  EXPECT_EQ(listed[3].version, 2);
  EXPECT_TRUE(listed[3].active);
  EXPECT_EQ(store->FindModel("lidar-person", 7)->model, "m");
  EXPECT_THROW(store->AddModel({"lidar-person", 0, 0, "", "r", "{}", false}), InvalidInput);
}

TEST_F(MapStoreTest, ZonesAreValidated) {
  auto store = Open();
  store->CreateSite(Rome());
  EXPECT_THROW(store->PutZone("mall", {"line", {{0, 0}, {1, 1}}}), InvalidInput);
  EXPECT_THROW(store->PutZone("mall", {"flat", {{0, 0}, {1, 1}, {2, 2}}}), InvalidInput);
  EXPECT_THROW(store->PutZone("mall", {"nan", {{0, 0}, {1, NAN}, {2, 0}}}), InvalidInput);
  EXPECT_THROW(store->PutZone("nowhere", {"z", {{0, 0}, {1, 0}, {0, 1}}}), NotFound);
  // A vertex at 1e9 m once overflowed every plan's cell count for the site; a zone larger than
  // planning covers, or with more vertices than it should walk, is refused when written.
  EXPECT_THROW(store->PutZone("mall", {"far", {{0, 0}, {1e9, 0}, {0, 1}}}), InvalidInput);
  EXPECT_THROW(store->PutZone("mall", {"huge", {{0, 0}, {1000, 0}, {1000, 1000}}}), InvalidInput);
  std::vector<geometry::Position> many;
  for (int k = 0; k < 1001; ++k) {
    many.push_back({10 * std::cos(k * 2 * M_PI / 1001), 10 * std::sin(k * 2 * M_PI / 1001)});
  }
  EXPECT_THROW(store->PutZone("mall", {"many", many}), InvalidInput);
  many.resize(1000);
  store->PutZone("mall", {"round", many});
  store->PutZone("mall", {"far but small", {{90'000, 0}, {90'010, 0}, {90'000, 10}}});
  EXPECT_EQ(store->ListZones("mall").size(), 2u);
  EXPECT_TRUE(store->DeleteZone("mall", "round"));
  EXPECT_TRUE(store->DeleteZone("mall", "far but small"));
  store->PutZone("mall", {"z", {{0, 0}, {1, 0}, {0, 1}}});
  store->PutZone("mall", {"z", {{0, 0}, {2, 0}, {0, 2}}});  // replaces
  EXPECT_EQ(store->ListZones("mall").size(), 1u);
  EXPECT_TRUE(store->DeleteZone("mall", "z"));
  EXPECT_FALSE(store->DeleteZone("mall", "z"));
}

TEST_F(MapStoreTest, BadMissionDataIsRejectedWholeAndNothingIsStored) {
  auto store = Open();
  store->CreateSite(Rome());
  maps::MissionData data = CorridorMission("m1");
  data.tracks[1].points[7].x = std::nan("");
  EXPECT_THROW(store->ImportMission(data), InvalidInput);
  EXPECT_FALSE(store->FindMission("m1"));
  data = CorridorMission("m1");
  data.mission.site_id = "nowhere";
  EXPECT_THROW(store->ImportMission(data), NotFound);
  EXPECT_EQ(store->IntegrityCheck(), "ok");
}

}  // namespace
}  // namespace cleanmap::mapstore

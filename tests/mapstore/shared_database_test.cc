// Two `cleanmap serve` processes on one PostgreSQL database, as behind a load balancer: what a
// robot writes through one, a tablet reads through the other on its very next request; a zone
// put through either is answered by both; a token revoked beside them is refused by both.
// PostgreSQL only (postgres.SharedDatabaseTest.*).
#include <gtest/gtest.h>

#include <Eigen/Core>
// Eigen before httplib.h: the resolver header httplib pulls in defines a macro `res`.
// clang-format off
#include <httplib.h>
// clang-format on
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "api/auth.h"
#include "mapstore/map_store.h"
#include "server/cli.h"
#include "tests/testing/corridor_mission.h"
#include "tests/testing/server_process.h"
#include "tests/testing/temp_dir.h"
#include "tests/testing/test_database.h"

namespace cleanmap {
namespace {

using nlohmann::json;

httplib::Headers Bearer(const std::string& token) { return {{"Authorization", "Bearer " + token}}; }

// The corridor mission as a robot sends it: created, its poses and tracks, then its end.
void SendMission(httplib::Client& http, const std::string& token, const std::string& id) {
  const maps::MissionData data = testing::CorridorMission(id);
  auto created = http.Post("/api/v1/sites/mall/missions", Bearer(token), json{{"id", id}}.dump(),
                           "application/json");
  ASSERT_TRUE(created && created->status == 201) << (created ? created->body : "no answer");
  json poses = json::array(), tracks = json::array();
  for (const maps::Pose& p : data.poses) {
    poses.push_back({{"t", p.t}, {"x", p.x}, {"y", p.y}, {"yaw", p.yaw}});
  }
  for (const maps::Track& track : data.tracks) {
    json points = json::array();
    for (const auto& q : track.points) points.push_back({{"t", q.t}, {"x", q.x}, {"y", q.y}});
    tracks.push_back({{"track_id", track.id}, {"points", points}});
  }
  for (const auto& [path, body] : {std::pair{"/poses", poses}, std::pair{"/tracks", tracks}}) {
    auto r =
        http.Post("/api/v1/missions/" + id + path, Bearer(token), body.dump(), "application/json");
    ASSERT_TRUE(r && r->status < 300) << path << ": " << (r ? r->body : "no answer");
  }
  auto ended = http.Post("/api/v1/missions/" + id + "/end", Bearer(token), "", "application/json");
  ASSERT_TRUE(ended && ended->status == 200) << (ended ? ended->body : "no answer");
}

TEST(SharedDatabaseTest, TwoServersOnOneDatabaseAnswerAsOne) {
  testing::TempDir dir("shared_database");
  testing::TestDatabase db(dir);
  ASSERT_TRUE(db.postgres()) << "run as postgres.SharedDatabaseTest.*";
  std::string robot, tablet, manager;
  {
    mapstore::MapStoreConfig config;
    config.path = db.path();
    mapstore::MapStore store(config);
    store.CreateSite(testing::RomeMall());
    robot = api::IssueToken(store, "robot", api::Role::kRobot);
    tablet = api::IssueToken(store, "tablet", api::Role::kViewer);
    manager = api::IssueToken(store, "manager", api::Role::kOperator);
  }
  testing::ServerProcess a(db.path()), b(db.path());
  httplib::Client to_a("127.0.0.1", a.port()), to_b("127.0.0.1", b.port());
  const std::string heatmap = "/api/v1/sites/mall/heatmaps/person_seconds.png?slot=mon-10";

  auto before = to_b.Get(heatmap, Bearer(tablet));
  ASSERT_TRUE(before && before->status == 200) << (before ? before->body : "no answer");
  SendMission(to_a, robot, "m1");
  auto after = to_b.Get(heatmap, Bearer(tablet));  // at once: no cache age to wait out
  ASSERT_TRUE(after && after->status == 200);
  EXPECT_NE(after->get_header_value("ETag"), before->get_header_value("ETag"));
  EXPECT_TRUE(after->body != before->body) << "the same PNG as before the mission";
  auto mission = to_b.Get("/api/v1/missions/m1", Bearer(tablet));
  ASSERT_TRUE(mission && mission->status == 200);
  EXPECT_TRUE(json::parse(mission->body).at("ended").get<bool>()) << mission->body;

  const json zone = {{"name", "corridor"}, {"polygon", {{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}}};
  auto put =
      to_b.Post("/api/v1/sites/mall/zones", Bearer(manager), zone.dump(), "application/json");
  ASSERT_TRUE(put && put->status == 201) << (put ? put->body : "no answer");
  auto zones = to_a.Get("/api/v1/sites/mall/zones", Bearer(tablet));
  ASSERT_TRUE(zones && zones->status == 200);
  EXPECT_EQ(json::parse(zones->body).at("zones").size(), 1u) << zones->body;
  auto when = to_a.Get(
      "/api/v1/sites/mall/when-to-clean?zone=corridor&duration=PT30M&from=2026-12-14T07:00:00Z&"
      "to=2026-12-21T07:00:00Z",
      Bearer(tablet));
  EXPECT_TRUE(when && when->status == 200) << (when ? when->body : "no answer");

  std::ostringstream out, err;
  ASSERT_EQ(server::RunCli({"token", "revoke", "--db", db.path(), "--name", "tablet"}, out, err), 0)
      << err.str();
  for (httplib::Client* http : {&to_a, &to_b}) {
    auto refused = http->Get(heatmap, Bearer(tablet));
    ASSERT_TRUE(refused);
    EXPECT_EQ(refused->status, 401);
  }
}

}  // namespace
}  // namespace cleanmap

// Every route through the real router and a real store, without sockets: the auth matrix, the
// happy paths, the bad-input matrix, caching, and the OpenAPI document covering every route.
#include "api/routes.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "api/problem_types.h"
#include "common/clock.h"
#include "common/time_format.h"
#include "maps/time_slots.h"
#include "tests/testing/api_matrix.h"
#include "tests/testing/api_request.h"
#include "tests/testing/scratch_store.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

class RoutesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    store_ = testing::ScratchStore(dir_, clock_);
    context_ = std::make_unique<ApiContext>(*store_, ApiConfig{});
    router_ = BuildRouter(*context_);
    robot_ = IssueToken(*store_, "robot", Role::kRobot);
    operator_ = IssueToken(*store_, "operator", Role::kOperator);
    viewer_ = IssueToken(*store_, "viewer", Role::kViewer);
  }

  ApiResponse Call(const std::string& method, const std::string& target, const std::string& token,
                   const std::string& body = "", const std::string& type = "application/json") {
    return router_->Dispatch(testing::MakeRequest(method, target, token, body, type));
  }
  json Json(const ApiResponse& r) { return json::parse(r.body); }

  testing::Send Sender() {
    return [this](const std::string& method, const std::string& target, const std::string& role,
                  const std::string& body, const std::string& type) {
      const std::map<std::string, std::string> tokens = {
          {"robot", robot_}, {"operator", operator_}, {"viewer", viewer_}, {"bogus", "cm_bogus"}};
      const auto it = tokens.find(role);
      const ApiResponse r = Call(method, target, it == tokens.end() ? "" : it->second, body,
                                 type.empty() ? "application/json" : type);
      return testing::Reply{r.status, r.content_type, r.body};
    };
  }
  void Seed() { ASSERT_TRUE(testing::SeedShop(Sender())); }

  testing::TempDir dir_{"routes_test"};
  // Monday 2026-12-07 08:10 UTC for every "now" of the store and the routes.
  std::shared_ptr<FakeClock> clock_ =
      std::make_shared<FakeClock>(ParseRfc3339("2026-12-07T08:10:00Z").value());
  std::unique_ptr<mapstore::MapStore> store_;
  std::unique_ptr<ApiContext> context_;
  std::unique_ptr<Router> router_;
  std::string robot_, operator_, viewer_;
};

TEST_F(RoutesTest, AuthMatrix) {
  Seed();
  testing::RunAuthMatrix(Sender());
}

// A contractor's tokens: robot r1 on site shop only, an operator of shop only.
TEST_F(RoutesTest, ScopedTokensTouchOnlyTheirSitesAndTheirRobotsMissions) {
  const std::string site = R"({"id": "%s", "name": "%s", "timezone": "UTC"})";
  for (const char* id : {"shop", "depot"}) {
    std::string body = site;
    body.replace(body.find("%s"), 2, id);
    body.replace(body.find("%s"), 2, id);
    ASSERT_EQ(Call("POST", "/api/v1/sites", operator_, body).status, 201);
  }
  const std::string r1 = IssueToken(*store_, "r1", Role::kRobot, "r1", {"shop"});
  const std::string r2 = IssueToken(*store_, "r2", Role::kRobot, "r2");
  const std::string shop_operator = IssueToken(*store_, "shop-op", Role::kOperator, "", {"shop"});
  // A mission a scoped robot starts is its robot's, whatever the body claims.
  EXPECT_EQ(Json(Call("POST", "/api/v1/sites/shop/missions", r1, R"({"id": "a"})"))["robot"], "r1");
  EXPECT_EQ(Call("POST", "/api/v1/sites/shop/missions", r1, R"({"id": "b", "robot": "r2"})").status,
            403);
  EXPECT_EQ(Call("POST", "/api/v1/sites/depot/missions", r1, R"({"id": "c"})").status, 403);
  ASSERT_EQ(Call("POST", "/api/v1/sites/shop/missions", r2, R"({"id": "d"})").status, 201);
  const std::string poses = R"([{"t": "2026-12-07T08:10:01Z", "x": 1, "y": 1, "yaw": 0}])";
  EXPECT_EQ(Call("POST", "/api/v1/missions/a/poses", r1, poses).status, 200);
  const ApiResponse foreign = Call("POST", "/api/v1/missions/d/poses", r1, poses);
  EXPECT_EQ(foreign.status, 403);
  EXPECT_NE(foreign.body.find("belongs to robot 'r2'"), std::string::npos) << foreign.body;
  EXPECT_EQ(Call("POST", "/api/v1/missions/a/end", r2, "{}").status, 403);
  EXPECT_EQ(Call("GET", "/api/v1/missions/d", r1).status, 200);  // reading is not owning
  EXPECT_EQ(Call("POST", "/api/v1/missions/a/poses", robot_, poses).status, 200);  // any robot
  // The shop's operator sees and changes the shop only.
  const json sites = Json(Call("GET", "/api/v1/sites", shop_operator))["sites"];
  ASSERT_EQ(sites.size(), 1u);
  EXPECT_EQ(sites[0]["id"], "shop");
  const std::string zone = R"({"name": "z", "polygon": [[0, 0], [4, 0], [4, 4]]})";
  EXPECT_EQ(Call("POST", "/api/v1/sites/shop/zones", shop_operator, zone).status, 201);
  EXPECT_EQ(Call("POST", "/api/v1/sites/depot/zones", shop_operator, zone).status, 403);
  EXPECT_EQ(Call("GET", "/api/v1/sites/depot/where-to-clean", shop_operator).status, 403);
  EXPECT_EQ(Call("POST", "/api/v1/sites", shop_operator,
                 R"({"id": "mall", "name": "Mall", "timezone": "UTC"})")
                .status,
            403);
  EXPECT_EQ(Call("GET", "/api/v1/sites", operator_).body.find("depot") != std::string::npos, true);
}

TEST_F(RoutesTest, IngestedMissionShowsInLayersAndHeatmaps) {
  Seed();
  const json mission = Json(Call("GET", "/api/v1/missions/m1", viewer_));
  EXPECT_EQ(mission["poses"], 601);
  EXPECT_EQ(mission["track_points"], 601);
  EXPECT_EQ(mission["ended"], true);
  EXPECT_EQ(mission["start"], "2026-12-07T09:00:00Z");

  const json layer =
      Json(Call("GET", "/api/v1/sites/shop/layers/person_seconds?mission=m1", viewer_));
  EXPECT_EQ(layer["cell_size"], 0.2);
  EXPECT_EQ(layer["frame"], "map");
  EXPECT_EQ(layer["mission"], "m1");
  double total = 0;
  int known = 0;
  for (const auto& row : layer["values"]) {
    for (const auto& v : row) {
      if (!v.is_null()) {
        total += v.get<double>();
        ++known;
      }
    }
  }
  EXPECT_NEAR(total, 600.0, 1e-6);  // the person stood for 600 s
  EXPECT_GT(known, 1000);           // the whole 10 m footprint is known (mostly zeros)
  const json slot_layer = Json(
      Call("GET", "/api/v1/sites/shop/layers/presence?slot=mon-10&bbox=0.9,0.9,1.1,1.1", viewer_));
  EXPECT_EQ(slot_layer["slot"], "mon-10");
  EXPECT_EQ(slot_layer["width"], 2);
  EXPECT_EQ(slot_layer["min_cell"]["i"], 4);
  EXPECT_DOUBLE_EQ(slot_layer["values"][0][0].get<double>(), 0.0);   // cell (4,4): nobody
  EXPECT_NEAR(slot_layer["values"][1][1].get<double>(), 1.0, 1e-9);  // cell (5,5): always occupied
  // Tuesday was never observed: the slot histogram takes Monday's same hour, each cell's FreMEn
  // its rhythm (here one mission: the cell's mean).
  auto presence_at = [&](const std::string& at, const std::string& model) {
    return Json(Call(
        "GET",
        "/api/v1/sites/shop/layers/presence?at=" + at + "&model=" + model + "&bbox=0.9,0.9,1.1,1.1",
        viewer_));
  };
  const json predicted = presence_at("2026-12-08T09:30:00Z", "fremen");
  EXPECT_EQ(predicted["at"], "2026-12-08T09:30:00Z");
  EXPECT_EQ(predicted["model"], "fremen");
  EXPECT_NEAR(predicted["values"][0][0].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(predicted["values"][1][1].get<double>(), 1.0, 1e-4);
  const json histogram = presence_at("2026-12-08T09:30:00Z", "histogram");
  EXPECT_NEAR(histogram["values"][0][0].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(histogram["values"][1][1].get<double>(), 1.0, 1e-9);
  // An hour no day was watched at: the histogram has nothing.
  const json unwatched = presence_at("2026-12-08T14:30:00Z", "histogram");
  EXPECT_TRUE(unwatched["values"][1][1].is_null());
  for (const char* bad : {"presence?at=soon", "presence?at=2026-12-08T09:30:00Z&model=magic",
                          "presence?slot=mon-10&model=fremen", "dirt?at=2026-12-08T09:30:00Z",
                          "presence?slot=mon-10&at=2026-12-08T09:30:00Z"}) {
    const ApiResponse r = Call("GET", std::string("/api/v1/sites/shop/layers/") + bad, viewer_);
    EXPECT_EQ(r.status, 400) << bad;
    EXPECT_EQ(r.content_type, "application/problem+json") << bad;
  }

  const ApiResponse png =
      Call("GET", "/api/v1/sites/shop/heatmaps/presence.png?slot=mon-10&scale=2", viewer_);
  ASSERT_EQ(png.status, 200);
  EXPECT_EQ(png.content_type, "image/png");
  EXPECT_EQ(png.body.substr(1, 3), "PNG");
  std::string etag;
  for (const auto& [k, v] : png.headers) {
    if (k == "ETag") etag = v;
  }
  ASSERT_FALSE(etag.empty());
  ApiRequest again;
  again.method = "GET";
  again.path = "/api/v1/sites/shop/heatmaps/presence.png";
  again.query = {{"slot", "mon-10"}, {"scale", "2"}};
  again.headers = {{"authorization", "Bearer " + viewer_}, {"if-none-match", etag}};
  EXPECT_EQ(router_->Dispatch(again).status, 304);
  // New data changes the ETag.
  ASSERT_EQ(Call("POST", "/api/v1/sites/shop/zones", operator_,
                 R"({"name":"hall","polygon":[[5,0],[9,0],[9,2]]})")
                .status,
            201);
  EXPECT_EQ(router_->Dispatch(again).status, 200);
  const json meta =
      Json(Call("GET", "/api/v1/sites/shop/heatmaps/presence.json?slot=mon-10&scale=2", viewer_));
  EXPECT_EQ(meta["colormap"], "viridis");
  EXPECT_EQ(meta["scale"], 2);
  EXPECT_GT(meta["width"].get<int>(), 90);
}

TEST_F(RoutesTest, PlanningAnswers) {
  Seed();
  // A second mission an hour later sees the aisle empty.
  ASSERT_EQ(Call("POST", "/api/v1/sites/shop/missions", robot_, R"({"id":"quiet"})").status, 201);
  json poses = json::array();
  for (int k = 0; k <= 600; ++k) {
    poses.push_back({{"t", ParseRfc3339("2026-12-07T10:00:00Z").value() + k},
                     {"x", 2.0},
                     {"y", 1.0},
                     {"yaw", 0.0}});
  }
  ASSERT_EQ(Call("POST", "/api/v1/missions/quiet/poses", robot_, poses.dump()).status, 200);
  ASSERT_EQ(Call("POST", "/api/v1/missions/quiet/end", robot_).status, 200);
  const json when = Json(Call("GET",
                              "/api/v1/sites/shop/when-to-clean?zone=aisle&duration=PT30M"
                              "&from=2026-12-07T08:00:00Z&to=2026-12-07T12:00:00Z&step=PT30M",
                              viewer_));
  ASSERT_EQ(when["candidates"].size(), 8u);  // 08:00, 08:30, ..., 11:30
  // 10:00Z-11:00Z (mon-11 local) was seen empty: it ranks first. 09:00Z-10:00Z (mon-10) had a
  // person in the aisle all along: it ranks last. Unseen hours get the mean of the two.
  const json& first = when["candidates"].front();
  EXPECT_EQ(first["start"], "2026-12-07T10:00:00Z");
  EXPECT_EQ(first["slots"], "mon-11");
  EXPECT_DOUBLE_EQ(first["expected_people"].get<double>(), 0.0);
  const json& last = when["candidates"].back();
  EXPECT_EQ(last["start"], "2026-12-07T09:30:00Z");
  EXPECT_TRUE(last["has_data"].get<bool>());
  EXPECT_NEAR(last["expected_people"].get<double>(), 1.0, 1e-9);
  const json& unseen = when["candidates"][4];
  EXPECT_FALSE(unseen["has_data"].get<bool>());
  EXPECT_NEAR(unseen["expected_people"].get<double>(), 0.5, 1e-9);
  const json where = Json(Call(
      "GET", "/api/v1/sites/shop/where-to-clean?at=2026-12-07T09:10:00Z&duration=PT20M", viewer_));
  ASSERT_EQ(where["zones"].size(), 1u);
  EXPECT_EQ(where["zones"][0]["zone"], "aisle");
  EXPECT_TRUE(where["zones"][0]["dirt_known"].get<bool>());
  EXPECT_FALSE(where["zones"][0]["reason"].get<std::string>().empty());
  // Two missions are too few to hold any out: the slot histogram answers, and says so.
  EXPECT_EQ(when["model"], "histogram");
  EXPECT_EQ(when["candidates"][0]["model"], "histogram");
  EXPECT_EQ(where["zones"][0]["model"], "histogram");
  // A person in the aisle all of 09:10-09:30: more than the default 0.2 people, so dry only.
  EXPECT_EQ(where["zones"][0]["method"], "dry");
  EXPECT_NE(where["zones"][0]["reason"].get<std::string>().find("slip hazard"), std::string::npos);
  const json quiet = Json(Call(
      "GET", "/api/v1/sites/shop/where-to-clean?at=2026-12-07T10:10:00Z&duration=PT20M", viewer_));
  EXPECT_EQ(quiet["zones"][0]["method"], "wet");
  // The day's schedule: the aisle goes where it was seen empty (mon-11 local = 10:00Z).
  const json plan =
      Json(Call("GET", "/api/v1/sites/shop/schedule?date=2026-12-07&duration=PT1H", viewer_));
  ASSERT_EQ(plan["windows"].size(), 1u) << plan.dump();
  EXPECT_EQ(plan["windows"][0]["zone"], "aisle");
  EXPECT_DOUBLE_EQ(plan["windows"][0]["expected_people"].get<double>(), 0.0);
  EXPECT_EQ(plan["windows"][0]["start"], "2026-12-07T10:00:00Z");
  // As iCalendar for fleet schedulers (asked by format or by Accept).
  const ApiResponse ics =
      Call("GET", "/api/v1/sites/shop/schedule?date=2026-12-07&duration=PT1H&format=ics", viewer_);
  ASSERT_EQ(ics.status, 200);
  EXPECT_EQ(ics.content_type, "text/calendar; charset=utf-8");
  EXPECT_EQ(ics.body.rfind("BEGIN:VCALENDAR\r\nVERSION:2.0\r\n", 0), 0u) << ics.body;
  EXPECT_NE(ics.body.find("DTSTART:20261207T100000Z\r\nDTEND:20261207T110000Z\r\n"),
            std::string::npos)
      << ics.body;
  EXPECT_NE(ics.body.find("UID:shop-20261207-aisle@cleanmap"), std::string::npos) << ics.body;
  EXPECT_EQ(ics.body.substr(ics.body.size() - 15), "END:VCALENDAR\r\n");
  for (size_t at = 0, next; (next = ics.body.find("\r\n", at)) != std::string::npos;
       at = next + 2) {
    EXPECT_LE(next - at, 75u);
  }
}

// The manager says when the shop is open: a Sunday it is shut is no longer predicted from the
// Monday the robot saw someone at that hour.
TEST_F(RoutesTest, OpeningHoursTellThePlannerWhenTheSiteIsShut) {
  Seed();
  const std::string query =
      "/api/v1/sites/shop/when-to-clean?zone=aisle&duration=PT1H"
      "&from=2026-12-13T09:00:00Z&to=2026-12-13T10:00:00Z&step=PT1H";  // Sunday, sun-10 local
  const json blind = Json(Call("GET", query, viewer_));
  ASSERT_EQ(blind["candidates"].size(), 1u) << blind.dump();
  EXPECT_GT(blind["candidates"][0]["expected_people"].get<double>(), 0.5) << blind.dump();
  const int64_t version = Json(Call("GET", "/api/v1/sites/shop", viewer_))["data_version"];
  const ApiResponse patched =
      Call("PATCH", "/api/v1/sites/shop", operator_,
           R"({"opening_hours": ["mon-fri 08:00-20:00", "sat 08:00-13:00"]})");
  ASSERT_EQ(patched.status, 200) << patched.body;
  EXPECT_EQ(Json(patched)["opening_hours"],
            json::array({"mon-fri 08:00-20:00", "sat 08:00-13:00"}));
  EXPECT_GT(Json(patched)["data_version"].get<int64_t>(), version);
  const json shut = Json(Call("GET", query, viewer_));
  EXPECT_DOUBLE_EQ(shut["candidates"][0]["expected_people"].get<double>(), 0.0) << shut.dump();
  // Robots and viewers may not change it; nor may anyone change the grid.
  EXPECT_EQ(Call("PATCH", "/api/v1/sites/shop", robot_, R"({"name": "x"})").status, 403);
  EXPECT_EQ(Call("PATCH", "/api/v1/sites/shop", viewer_, R"({"name": "x"})").status, 403);
  // What GET gave, written back with new hours, is a patch like any other.
  json read = Json(Call("GET", "/api/v1/sites/shop", viewer_));
  read["opening_hours"] = json::array({"mon-sun 07:00-22:00"});
  const ApiResponse written_back = Call("PATCH", "/api/v1/sites/shop", operator_, read.dump());
  ASSERT_EQ(written_back.status, 200) << written_back.body;
  EXPECT_EQ(Json(written_back)["opening_hours"], json::array({"mon-sun 07:00-22:00"}));
  const ApiResponse fixed =
      Call("PATCH", "/api/v1/sites/shop", operator_, R"({"slot_minutes": 30})");
  EXPECT_EQ(fixed.status, 409);
  EXPECT_NE(fixed.body.find("site-fixed"), std::string::npos) << fixed.body;
  EXPECT_EQ(Call("PATCH", "/api/v1/sites/shop", operator_, R"({"opening_hours": ["sun"]})").status,
            400);
}

TEST_F(RoutesTest, BadInputGetsClearProblemsAndStoresNothing) {
  Seed();
  testing::RunBadInputMatrix(Sender());
  // Nothing of the rejected pose batches was stored.
  EXPECT_EQ(Json(Call("GET", "/api/v1/missions/m2", viewer_))["poses"], 0);
}

TEST_F(RoutesTest, DefaultsThatMeanNowReadTheInjectedClock) {
  Seed();
  // when-to-clean without ?from= starts at the next whole step after now (08:10 -> 08:30).
  const json when = Json(Call(
      "GET", "/api/v1/sites/shop/when-to-clean?zone=aisle&duration=PT30M&step=PT30M", viewer_));
  ASSERT_FALSE(when["candidates"].empty()) << when.dump();
  std::string earliest = "9999";
  for (const json& c : when["candidates"])
    earliest = std::min(earliest, c["start"].get<std::string>());
  EXPECT_EQ(earliest, "2026-12-07T08:30:00Z");
  // ?slot=now is the slot the clock is in, in the site's time zone.
  clock_->Set(ParseRfc3339("2026-12-08T17:45:00Z").value());
  const json now = Json(Call("GET", "/api/v1/sites/shop/layers/presence?slot=now", viewer_));
  const maps::SlotScheme scheme(store_->GetSite("shop").timezone, 60);
  EXPECT_EQ(now["slot"], scheme.Label(scheme.SlotAt(clock_->Now())));
  // A generated mission id carries the clock's time; a site's creation time is the clock's.
  const json generated = Json(Call("POST", "/api/v1/sites/shop/missions", robot_));
  EXPECT_EQ(generated["id"].get<std::string>().rfind("m-20261208T174500Z-", 0), 0u)
      << generated.dump();
}

TEST_F(RoutesTest, MissionCreationIsIdempotentAndIdsAreGenerated) {
  Seed();
  const ApiResponse again = Call("POST", "/api/v1/sites/shop/missions", robot_, R"({"id":"m1"})");
  EXPECT_EQ(again.status, 200);
  const ApiResponse generated = Call("POST", "/api/v1/sites/shop/missions", robot_);
  EXPECT_EQ(generated.status, 201);
  EXPECT_EQ(Json(generated)["id"].get<std::string>().rfind("m-", 0), 0u);
  ASSERT_EQ(Call("POST", "/api/v1/sites", operator_, R"({"id":"other","timezone":"UTC"})").status,
            201);
  EXPECT_EQ(Call("POST", "/api/v1/sites/other/missions", robot_, R"({"id":"m1"})").status, 409);
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST_F(RoutesTest, LidarPerceptionRouteDetectsInUploadedClouds) {
  const std::string scan = FileBytes("../shared/data/pointclouds/fast_gicp/251370668.pcd");
  const ApiResponse pcd =
      Call("POST", "/api/v1/perception/lidar", robot_, scan, "application/x-pcd");
  ASSERT_EQ(pcd.status, 200) << pcd.body;
  const json found = Json(pcd);
  EXPECT_EQ(found["frame"], "sensor");
  EXPECT_EQ(found["points"], 69088 - 5032);
  EXPECT_EQ(found["dropped_points"], 5032);
  ASSERT_FALSE(found["detections"].empty());
  for (const auto& d : found["detections"]) {
    EXPECT_GE(d["probability"].get<double>(), 0.7);
    EXPECT_TRUE(d["person"].get<bool>());
  }
  const ApiResponse all =
      Call("POST", "/api/v1/perception/lidar?candidates=true", robot_, scan, "application/x-pcd");
  EXPECT_GE(Json(all)["candidates"].size(), found["detections"].size());
  EXPECT_EQ(Json(all)["candidates"][0]["features"].size(), 71u);
  // The KITTI pedestrian as raw float32 records.
  const std::string bin = FileBytes("../shared/data/pointclouds/kitti/000000_Pedestrian_0.bin");
  const ApiResponse raw =
      Call("POST", "/api/v1/perception/lidar", robot_, bin, "application/octet-stream");
  ASSERT_EQ(raw.status, 200) << raw.body;
  EXPECT_EQ(Json(raw)["points"], 377);
  // Mistakes.
  EXPECT_EQ(
      Call("POST", "/api/v1/perception/lidar", viewer_, bin, "application/octet-stream").status,
      403);
  EXPECT_EQ(Call("POST", "/api/v1/perception/lidar", robot_, bin, "application/json").status, 415);
  EXPECT_EQ(Call("POST", "/api/v1/perception/lidar", robot_, bin.substr(0, 10),
                 "application/octet-stream")
                .status,
            400);
  const ApiResponse junk =
      Call("POST", "/api/v1/perception/lidar", robot_, "not a cloud", "application/x-pcd");
  EXPECT_EQ(junk.status, 400);
  EXPECT_NE(Json(junk)["detail"].get<std::string>().find("not a readable PCD"), std::string::npos);
}

TEST_F(RoutesTest, LidarFramesOfAMissionStoreMapFrameDetections) {
  Seed();
  ASSERT_EQ(Call("POST", "/api/v1/sites/shop/missions", robot_, R"({"id":"scan"})").status, 201);
  const std::string scan = FileBytes("../shared/data/pointclouds/fast_gicp/251370668.pcd");
  // Robot at (100, 50) facing +y: a person at sensor (sx, sy) is at map (100 - sy, 50 + sx).
  const ApiResponse r = Call("POST",
                             "/api/v1/missions/scan/frames/lidar?t=2026-12-07T10:00:00Z&x=100&y=50&"
                             "yaw=1.5707963267948966",
                             robot_, scan, "application/x-pcd");
  ASSERT_EQ(r.status, 200) << r.body;
  const json sensor =
      Json(Call("POST", "/api/v1/perception/lidar", robot_, scan, "application/x-pcd"));
  const json map = Json(r);
  ASSERT_EQ(map["detections"].size(), sensor["detections"].size());
  ASSERT_FALSE(map["detections"].empty());
  EXPECT_NEAR(map["detections"][0]["x"].get<double>(),
              100.0 - sensor["detections"][0]["centroid"]["y"].get<double>(), 1e-4);
  EXPECT_NEAR(map["detections"][0]["y"].get<double>(),
              50.0 + sensor["detections"][0]["centroid"]["x"].get<double>(), 1e-4);
  const json mission = Json(Call("GET", "/api/v1/missions/scan", viewer_));
  EXPECT_EQ(mission["detections"], map["detections"].size());
  EXPECT_EQ(mission["poses"], 1);
  // The frame went into the site's OctoMap; the static map is stored when the mission ends.
  EXPECT_EQ(Call("GET", "/api/v1/sites/shop/static-map.json", viewer_).status, 404);
  ASSERT_EQ(Call("POST", "/api/v1/missions/scan/end", robot_, "").status, 200);
  const ApiResponse static_map = Call("GET", "/api/v1/sites/shop/static-map.json", viewer_);
  ASSERT_EQ(static_map.status, 200) << static_map.body;
  EXPECT_GT(Json(static_map)["occupied_cells"].get<int>(), 100);
  EXPECT_GT(Json(static_map)["free_cells"].get<int>(), 1000);
  EXPECT_EQ(Call("GET", "/api/v1/sites/shop/static-map.png", viewer_).content_type, "image/png");
  ASSERT_EQ(Call("POST", "/api/v1/sites/shop/missions", robot_, R"({"id":"scan2"})").status, 201);
  EXPECT_EQ(Call("POST", "/api/v1/missions/scan2/frames/lidar?x=1&y=2&yaw=0", robot_, scan,
                 "application/x-pcd")
                .status,
            400);
  EXPECT_EQ(Call("POST", "/api/v1/missions/nope/frames/lidar?t=1&x=1&y=2&yaw=0", robot_, scan,
                 "application/x-pcd")
                .status,
            404);
  EXPECT_EQ(Call("POST", "/api/v1/missions/m1/frames/lidar?t=1&x=1&y=2&yaw=0", robot_, scan,
                 "application/x-pcd")
                .status,
            409);  // m1 has ended
}

TEST_F(RoutesTest, LaserScansOfAMissionBecomeLegDetectionsAndLiveTracks) {
  ASSERT_EQ(Call("POST", "/api/v1/sites", operator_, R"({"id":"hall","timezone":"UTC"})").status,
            201);
  ASSERT_EQ(Call("POST", "/api/v1/sites/hall/missions", robot_, R"({"id":"walk"})").status, 201);
  // A person (two legs 0.22 m apart) walking across in front of the robot at (5, 5) facing +x,
  // a wall 6 m ahead; 10 scans at 10 Hz.
  const double t0 = 1796637600;
  int people_seen = 0;
  for (int k = 0; k < 10; ++k) {
    const double px = 2.5, py = -0.5 + 0.1 * k;
    json scan = {{"t", t0 + 0.1 * k},      {"pose", {{"x", 5.0}, {"y", 5.0}, {"yaw", 0.0}}},
                 {"angle_min", -M_PI / 2}, {"angle_increment", 0.00613592},
                 {"range_min", 0.02},      {"range_max", 11.0}};
    json ranges = json::array();
    for (int b = 0; b < 512; ++b) {
      const double a = -M_PI / 2 + b * 0.00613592, dx = std::cos(a), dy = std::sin(a);
      double best = dx > 1e-6 ? 6.0 / dx : 1e9;
      for (const double ly : {py - 0.11, py + 0.11}) {
        const double bb = -(px * dx + ly * dy), c = px * px + ly * ly - 0.07 * 0.07;
        const double disc = bb * bb - c;
        if (disc >= 0 && -bb - std::sqrt(disc) > 0) best = std::min(best, -bb - std::sqrt(disc));
      }
      ranges.push_back(best <= 11.0 ? json(best) : json(nullptr));
    }
    scan["ranges"] = ranges;
    const ApiResponse r = Call("POST", "/api/v1/missions/walk/frames/scan2d", robot_, scan.dump());
    ASSERT_EQ(r.status, 200) << r.body;
    const json answer = Json(r);
    for (const auto& p : answer["people"]) {
      EXPECT_NEAR(p["x"].get<double>(), 5.0 + px, 0.1);
      EXPECT_NEAR(p["y"].get<double>(), 5.0 + py, 0.1);
      ++people_seen;
    }
  }
  EXPECT_GE(people_seen, 8);
  EXPECT_EQ(Json(Call("GET", "/api/v1/missions/walk", viewer_))["detections"], people_seen);
  const json live = Json(Call("GET", "/api/v1/missions/walk/tracks/live", viewer_));
  ASSERT_EQ(live["tracks"].size(), 1u) << live.dump();
  // Stateless: the same scan answers in the laser frame.
  json last = {{"angle_min", -0.5},
               {"angle_increment", 0.01},
               {"range_min", 0.02},
               {"range_max", 11.0},
               {"ranges", json::array({1.0, nullptr, 2.0})}};
  const ApiResponse stateless = Call("POST", "/api/v1/perception/scan2d", robot_, last.dump());
  ASSERT_EQ(stateless.status, 200) << stateless.body;
  EXPECT_EQ(Json(stateless)["frame"], "laser");
  EXPECT_TRUE(Json(stateless)["people"].empty());
}

// The spec read as YAML (yaml-cpp), the way every OpenAPI tool reads it: one operation per route,
// each with an operationId, a typed 2xx answer and the problems its checks can answer.
class OpenApiTest : public RoutesTest {
 protected:
  void SetUp() override {
    RoutesTest::SetUp();
    spec_ = YAML::Load(kOpenApiYaml);
  }
  YAML::Node Operation(const Route& route) const {
    std::string method = route.method;
    for (char& c : method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return spec_["paths"][route.pattern][method];
  }
  YAML::Node spec_;
};

TEST_F(OpenApiTest, EveryRouteIsOneOperationAndNoOperationIsMissingItsRoute) {
  size_t documented = 0;
  for (const auto& path : spec_["paths"]) documented += path.second.size();
  for (const Route& route : router_->routes()) {
    EXPECT_TRUE(Operation(route).IsMap())
        << route.method << " " << route.pattern << " is missing from api/openapi.yaml";
  }
  EXPECT_EQ(documented, router_->routes().size()) << "the spec documents routes that do not exist";
}

TEST_F(OpenApiTest, EveryOperationHasAnIdATypedAnswerAndTheProblemsItsChecksGive) {
  std::set<std::string> ids;
  for (const Route& route : router_->routes()) {
    const YAML::Node op = Operation(route);
    if (!op.IsMap()) continue;  // reported by the test above
    const std::string name = route.method + " " + route.pattern;
    const std::string id = op["operationId"].as<std::string>("");
    EXPECT_FALSE(id.empty()) << name << " has no operationId";
    EXPECT_TRUE(ids.insert(id).second) << "operationId " << id << " is used twice";
    const YAML::Node responses = op["responses"];
    for (const auto& r : responses) {
      const std::string status = r.first.as<std::string>();
      if (status[0] != '2' || status == "204") continue;  // 204: no content to describe
      EXPECT_TRUE(r.second["content"].IsMap()) << name << " " << status << " has no content";
      for (const auto& media : r.second["content"]) {
        EXPECT_TRUE(media.second["schema"].IsMap())
            << name << " " << status << " " << media.first << " has no schema";
      }
    }
    const bool in_path = route.pattern.find("{site}") != std::string::npos ||
                         route.pattern.find("{mission}") != std::string::npos;
    std::vector<std::string> expected;
    if (!route.roles.empty()) expected.push_back("401");
    if (!route.roles.empty() && (route.roles.size() < 3 || in_path)) expected.push_back("403");
    if (in_path) expected.push_back("404");
    if (route.method == "POST") expected.insert(expected.end(), {"400", "415"});
    for (const std::string& status : expected) {
      EXPECT_TRUE(responses[status].IsMap()) << name << " does not document " << status;
    }
  }
}

TEST_F(OpenApiTest, TheProblemTypesAreTheServersOwn) {
  std::set<std::string> listed, served;
  for (const auto& uri : spec_["components"]["schemas"]["Problem"]["properties"]["type"]["enum"]) {
    listed.insert(uri.as<std::string>());
  }
  for (const ProblemType& t : ProblemTypes()) served.insert(ProblemTypeUri(t.name));
  EXPECT_EQ(listed, served);
  const ApiResponse described = Call("GET", "/api/v1/problems/mission-ended", "");
  ASSERT_EQ(described.status, 200) << described.body;
  EXPECT_EQ(Json(described)["status"], 409);
  EXPECT_EQ(Call("GET", "/api/v1/problems/nothing-like-it", "").status, 404);
}

// A description with an unquoted ", " inside a flow mapping ({type: string, description: a, b})
// parses as a stray key: JSON Schema ignores unknown keywords, so only a keyword list notices.
void ExpectOnlySchemaKeywords(const YAML::Node& schema, const std::string& where) {
  static const std::set<std::string> kKeywords = {"type",        "properties",
                                                  "items",       "required",
                                                  "enum",        "const",
                                                  "oneOf",       "anyOf",
                                                  "allOf",       "$ref",
                                                  "description", "format",
                                                  "minimum",     "maximum",
                                                  "minItems",    "maxItems",
                                                  "maxLength",   "exclusiveMinimum",
                                                  "pattern",     "default",
                                                  "readOnly",    "contentMediaType"};
  if (!schema.IsMap()) return;
  for (const auto& entry : schema) {
    const std::string key = entry.first.as<std::string>();
    EXPECT_TRUE(kKeywords.count(key)) << where << " has an unknown keyword '" << key << "'";
    if (key == "properties") {
      for (const auto& p : entry.second) {
        ExpectOnlySchemaKeywords(p.second, where + "/" + p.first.as<std::string>());
      }
    } else if (key == "items") {
      ExpectOnlySchemaKeywords(entry.second, where + "/items");
    } else if (key == "oneOf" || key == "anyOf" || key == "allOf") {
      for (const auto& s : entry.second) ExpectOnlySchemaKeywords(s, where + "/" + key);
    }
  }
}

void ExpectSchemasUnder(const YAML::Node& node, const std::string& where) {
  if (node.IsSequence()) {
    for (const auto& n : node) ExpectSchemasUnder(n, where);
  }
  if (!node.IsMap()) return;
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (key == "schema") {
      ExpectOnlySchemaKeywords(entry.second, where);
    } else {
      ExpectSchemasUnder(entry.second, where + "/" + key);
    }
  }
}

TEST_F(OpenApiTest, SchemasHoldOnlySchemaKeywords) {
  for (const auto& s : spec_["components"]["schemas"]) {
    ExpectOnlySchemaKeywords(s.second, "components/schemas/" + s.first.as<std::string>());
  }
  ExpectSchemasUnder(spec_["paths"], "paths");
  ExpectSchemasUnder(spec_["components"]["parameters"], "components/parameters");
  ExpectSchemasUnder(spec_["components"]["responses"], "components/responses");
}

}  // namespace
}  // namespace cleanmap::api

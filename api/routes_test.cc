// Every route through the real router and a real store, without sockets: the auth matrix, the
// happy paths, the bad-input matrix, caching, and the OpenAPI document covering every route.
#include "api/routes.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "mapstore/time_format.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

class RoutesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mapstore::MapStoreConfig config;
    config.path = dir_.File("map.db");
    config.synchronous_full = false;
    store_ = std::make_unique<mapstore::MapStore>(config);
    context_ = std::make_unique<ApiContext>(*store_, ApiConfig{});
    router_ = BuildRouter(*context_);
    robot_ = IssueToken(*store_, "robot", Role::kRobot);
    operator_ = IssueToken(*store_, "operator", Role::kOperator);
    viewer_ = IssueToken(*store_, "viewer", Role::kViewer);
  }

  ApiResponse Call(const std::string& method, const std::string& target, const std::string& token,
                   const std::string& body = "", const std::string& type = "application/json") {
    ApiRequest r;
    r.method = method;
    const size_t q = target.find('?');
    r.path = target.substr(0, q);
    if (q != std::string::npos) {
      std::stringstream query(target.substr(q + 1));
      std::string pair;
      while (std::getline(query, pair, '&')) {
        const size_t eq = pair.find('=');
        r.query.emplace(pair.substr(0, eq), eq == std::string::npos ? "" : pair.substr(eq + 1));
      }
    }
    if (!token.empty()) r.headers["authorization"] = "Bearer " + token;
    if (!body.empty()) r.headers["content-type"] = type;
    r.body = body;
    return router_->Dispatch(r);
  }
  json Json(const ApiResponse& r) { return json::parse(r.body); }

  // A site with a zone and one ended mission: someone stands in the aisle on Monday 10:00.
  void Seed() {
    ASSERT_EQ(Call("POST", "/api/v1/sites", operator_,
                   R"({"id":"shop","timezone":"Europe/Rome","name":"Shop"})")
                  .status,
              201);
    ASSERT_EQ(Call("POST", "/api/v1/sites/shop/zones", operator_,
                   R"({"name":"aisle","polygon":[[0,0],[4,0],[4,2],[0,2]]})")
                  .status,
              201);
    ASSERT_EQ(
        Call("POST", "/api/v1/sites/shop/missions", robot_, R"({"id":"m1","robot":"r1"})").status,
        201);
    json poses = json::array(), points = json::array();
    const double t0 = mapstore::ParseRfc3339("2026-12-07T10:00:00+01:00").value();
    for (int k = 0; k <= 600; ++k) {
      poses.push_back({{"t", t0 + k}, {"x", 2.0}, {"y", 1.0}, {"yaw", 0.0}});
      points.push_back({{"t", mapstore::FormatRfc3339(t0 + k)}, {"x", 1.0}, {"y", 1.0}});
    }
    ASSERT_EQ(Call("POST", "/api/v1/missions/m1/poses", robot_, poses.dump()).status, 200);
    ASSERT_EQ(Call("POST", "/api/v1/missions/m1/tracks", robot_,
                   json::array({{{"track_id", 7}, {"points", points}}}).dump())
                  .status,
              200);
    ASSERT_EQ(
        Call("POST", "/api/v1/missions/m1/dirt", robot_,
             json::array({{{"t", t0 + 5}, {"x", 3.1}, {"y", 1.1}, {"score", 9.5}, {"dirty", true}}})
                 .dump())
            .status,
        200);
    ASSERT_EQ(Call("POST", "/api/v1/missions/m1/end", robot_).status, 200);
  }

  testing::TempDir dir_{"routes_test"};
  std::unique_ptr<mapstore::MapStore> store_;
  std::unique_ptr<ApiContext> context_;
  std::unique_ptr<Router> router_;
  std::string robot_, operator_, viewer_;
};

TEST_F(RoutesTest, AuthMatrix) {
  Seed();
  struct Case {
    std::string method, target, body;
    std::set<std::string> allowed;  // roles answered with something other than 401/403
  };
  const std::vector<Case> cases = {
      {"GET", "/api/v1/sites", "", {"robot", "operator", "viewer"}},
      {"POST", "/api/v1/sites", R"({"id":"s2","timezone":"UTC"})", {"operator"}},
      {"GET", "/api/v1/sites/shop", "", {"robot", "operator", "viewer"}},
      {"GET", "/api/v1/sites/shop/missions", "", {"robot", "operator", "viewer"}},
      {"POST", "/api/v1/sites/shop/missions", R"({"id":"m9"})", {"robot"}},
      {"GET", "/api/v1/missions/m1", "", {"robot", "operator", "viewer"}},
      {"POST", "/api/v1/missions/m9/poses", "[]", {"robot"}},
      {"POST", "/api/v1/missions/m9/tracks", "[]", {"robot"}},
      {"POST", "/api/v1/missions/m9/dirt", "[]", {"robot"}},
      {"POST", "/api/v1/missions/m9/end", "", {"robot"}},
      {"GET", "/api/v1/sites/shop/layers/presence?slot=mon-10", "", {"operator", "viewer"}},
      {"GET", "/api/v1/sites/shop/heatmaps/presence.png?slot=mon-10", "", {"operator", "viewer"}},
      {"GET", "/api/v1/sites/shop/heatmaps/presence.json?slot=mon-10", "", {"operator", "viewer"}},
      {"GET", "/api/v1/sites/shop/zones", "", {"operator", "viewer"}},
      {"POST",
       "/api/v1/sites/shop/zones",
       R"({"name":"z","polygon":[[0,0],[1,0],[0,1]]})",
       {"operator"}},
      {"DELETE", "/api/v1/sites/shop/zones/z", "", {"operator"}},
      {"GET", "/api/v1/sites/shop/when-to-clean?zone=aisle", "", {"operator", "viewer"}},
      {"GET", "/api/v1/sites/shop/where-to-clean", "", {"operator", "viewer"}},
      {"GET", "/metrics", "", {"operator", "viewer"}},
  };
  const std::map<std::string, std::string> tokens = {
      {"robot", robot_}, {"operator", operator_}, {"viewer", viewer_}};
  for (const Case& c : cases) {
    EXPECT_EQ(Call(c.method, c.target, "", c.body).status, 401) << c.method << " " << c.target;
    EXPECT_EQ(Call(c.method, c.target, "cm_not_a_token", c.body).status, 401) << c.target;
    for (const auto& [role, token] : tokens) {
      const int status = Call(c.method, c.target, token, c.body).status;
      if (c.allowed.count(role)) {
        EXPECT_LT(status, 400) << role << " " << c.method << " " << c.target;
      } else {
        EXPECT_EQ(status, 403) << role << " " << c.method << " " << c.target;
      }
    }
  }
  for (const char* open : {"/healthz", "/readyz", "/api/v1/openapi.yaml"}) {
    EXPECT_EQ(Call("GET", open, "").status, 200) << open;
  }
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
    poses.push_back({{"t", mapstore::ParseRfc3339("2026-12-07T10:00:00Z").value() + k},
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
}

TEST_F(RoutesTest, BadInputGetsClearProblemsAndStoresNothing) {
  Seed();
  struct Case {
    std::string method, target, token, body, type;
    int status;
    std::string detail;  // a fragment the detail must contain
  };
  const std::string r = robot_, o = operator_, v = viewer_;
  const std::vector<Case> cases = {
      {"POST", "/api/v1/sites", o, "{not json", "application/json", 400, "not valid JSON"},
      {"POST", "/api/v1/sites", o, R"({"id":"x"})", "application/json", 400,
       "/timezone is missing"},
      {"POST", "/api/v1/sites", o, R"({"id":"x","timezone":"Mars/Base"})", "application/json", 400,
       "unknown IANA time zone"},
      {"POST", "/api/v1/sites", o, R"({"id":"shop","timezone":"UTC"})", "application/json", 409,
       "already exists"},
      {"POST", "/api/v1/sites", o, R"({"id":"x","timezone":"UTC"})", "text/plain", 415,
       "application/json"},
      {"POST", "/api/v1/sites/shop/missions", r, R"({"id":"m2"})", "application/json", 201, ""},
      {"POST", "/api/v1/missions/m2/poses", r, R"([{"t":1,"x":"NaN","y":0,"yaw":0}])",
       "application/json", 400, "/0/x must be a finite number"},
      {"POST", "/api/v1/missions/m2/poses", r, R"([{"t":1,"x":1e999,"y":0,"yaw":0}])",
       "application/json", 400, "number overflow"},
      {"POST", "/api/v1/missions/m2/poses", r, R"({"t":1})", "application/json", 400,
       "must be an array"},
      {"POST", "/api/v1/missions/m2/tracks", r,
       R"([{"track_id":1,"points":[{"t":"yesterday","x":0,"y":0}]}])", "application/json", 400,
       "/0/points/0/t must be an RFC 3339 time"},
      {"POST", "/api/v1/missions/m2/dirt", r, R"([{"t":1,"x":0,"y":0,"score":1,"dirty":"yes"}])",
       "application/json", 400, "/0/dirty must be true or false"},
      {"POST", "/api/v1/missions/nope/poses", r, "[]", "application/json", 404, "no mission"},
      {"POST", "/api/v1/missions/m1/poses", r, R"([{"t":1,"x":0,"y":0,"yaw":0}])",
       "application/json", 409, "has ended"},
      {"GET", "/api/v1/sites/shop/layers/presence", v, "", "", 400, "exactly one of"},
      {"GET", "/api/v1/sites/shop/layers/presence?slot=noon", v, "", "", 400,
       "unknown slot 'noon'"},
      {"GET", "/api/v1/sites/shop/layers/smell?slot=mon-10", v, "", "", 404, "no layer 'smell'"},
      {"GET", "/api/v1/sites/nowhere/layers/presence?slot=mon-10", v, "", "", 404, "no site"},
      {"GET", "/api/v1/sites/shop/layers/presence?slot=mon-10&bbox=0,0,1", v, "", "", 400, "bbox"},
      {"GET", "/api/v1/sites/shop/layers/presence?slot=mon-10&bbox=-1e5,-1e5,1e5,1e5", v, "", "",
       422, "more than"},
      {"GET", "/api/v1/sites/shop/heatmaps/presence.png?slot=mon-10&scale=99", v, "", "", 400,
       "scale"},
      {"POST", "/api/v1/sites/shop/zones", o, R"({"name":"z","polygon":[[0,0],[1,1]]})",
       "application/json", 400, "at least 3 vertices"},
      {"POST", "/api/v1/sites/shop/zones", o, R"({"name":"z","polygon":[[0,0],[1,"a"],[2,0]]})",
       "application/json", 400, "/polygon/1"},
      {"DELETE", "/api/v1/sites/shop/zones/nothere", o, "", "", 404, "no zone"},
      {"GET", "/api/v1/sites/shop/when-to-clean", v, "", "", 400, "?zone=NAME is required"},
      {"GET", "/api/v1/sites/shop/when-to-clean?zone=roof", v, "", "", 404, "no zone 'roof'"},
      {"GET", "/api/v1/sites/shop/when-to-clean?zone=aisle&duration=45min", v, "", "", 400,
       "ISO 8601 duration"},
      {"GET",
       "/api/v1/sites/shop/"
       "when-to-clean?zone=aisle&from=2026-12-07T10:00:00Z&to=2026-12-07T09:00:00Z",
       v, "", "", 400, "end after it starts"},
      {"GET", "/api/v1/sites/shop/where-to-clean?at=tomorrow", v, "", "", 400, "RFC 3339"},
      {"GET", "/api/v1/nothing", v, "", "", 404, "no route"},
  };
  for (const Case& c : cases) {
    const ApiResponse resp = Call(c.method, c.target, c.token, c.body, c.type);
    EXPECT_EQ(resp.status, c.status) << c.method << " " << c.target << ": " << resp.body;
    if (c.status >= 400) {
      EXPECT_EQ(resp.content_type, "application/problem+json") << c.target;
      const json problem = Json(resp);
      EXPECT_EQ(problem["status"], c.status);
      EXPECT_NE(problem["detail"].get<std::string>().find(c.detail), std::string::npos)
          << c.target << ": " << problem["detail"];
    }
  }
  // Nothing of the rejected pose batches was stored.
  EXPECT_EQ(Json(Call("GET", "/api/v1/missions/m2", v))["poses"], 0);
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

TEST_F(RoutesTest, OpenApiDescribesEveryRegisteredRoute) {
  std::map<std::string, std::set<std::string>> documented;  // path -> methods
  std::istringstream yaml(kOpenApiYaml);
  std::string line, current;
  bool in_paths = false;
  const std::regex path_line(R"(^  (/\S*):\s*$)"),
      method_line(R"(^    (get|post|put|patch|delete):)");
  std::smatch m;
  while (std::getline(yaml, line)) {
    if (line == "paths:") {
      in_paths = true;
      continue;
    }
    if (!in_paths) continue;
    if (std::regex_match(line, m, path_line)) {
      current = m[1];
    } else if (std::regex_search(line, m, method_line) && !current.empty()) {
      std::string method = m[1];
      for (char& ch : method) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      documented[current].insert(method);
    }
  }
  ASSERT_FALSE(documented.empty());
  for (const Route& route : router_->routes()) {
    EXPECT_TRUE(documented[route.pattern].count(route.method))
        << route.method << " " << route.pattern << " is missing from api/openapi.yaml";
  }
  size_t documented_count = 0;
  for (const auto& [path, methods] : documented) documented_count += methods.size();
  EXPECT_EQ(documented_count, router_->routes().size())
      << "the spec documents routes that do not exist";
}

}  // namespace
}  // namespace cleanmap::api

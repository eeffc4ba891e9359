// The request matrices every API test runs: the same auth matrix and bad-input matrix go through
// the router in-process (api/routes_test.cc) and through the real server over HTTP
// (tests/api/server_integration_test.cc), against the same seeded site.
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "common/time_format.h"

namespace cleanmap::testing {

struct Reply {
  int status = 0;
  std::string content_type;
  std::string body;
};

// Sends one request as a role ("robot", "operator", "viewer", or "" for no token).
using Send = std::function<Reply(const std::string& method, const std::string& target,
                                 const std::string& role, const std::string& body,
                                 const std::string& content_type)>;

struct AuthCase {
  std::string method, target, body;
  std::set<std::string> allowed;  // roles answered with something other than 401/403
};

struct BadInputCase {
  std::string method, target, role, body, type;
  int status;
  std::string detail;  // a fragment the problem's detail must contain
};

// Site "shop" (Europe/Rome) with zone "aisle" and an ended mission "m1": a person stands at
// (1, 1) for 600 s from Monday 2026-12-07 10:00 local while the robot watches from (2, 1).
// Returns false (after reporting) if a step fails.
inline bool SeedShop(const Send& send) {
  using nlohmann::json;
  auto expect = [](const Reply& r, int status, const char* what) {
    if (r.status == status) return true;
    ADD_FAILURE() << what << ": status " << r.status << " " << r.body;
    return false;
  };
  const std::string type = "application/json";
  if (!expect(send("POST", "/api/v1/sites", "operator",
                   R"({"id":"shop","timezone":"Europe/Rome","name":"Shop"})", type),
              201, "create site")) {
    return false;
  }
  if (!expect(send("POST", "/api/v1/sites/shop/zones", "operator",
                   R"({"name":"aisle","polygon":[[0,0],[4,0],[4,2],[0,2]]})", type),
              201, "create zone")) {
    return false;
  }
  if (!expect(
          send("POST", "/api/v1/sites/shop/missions", "robot", R"({"id":"m1","robot":"r1"})", type),
          201, "create mission")) {
    return false;
  }
  json poses = json::array(), points = json::array();
  const double t0 = ParseRfc3339("2026-12-07T10:00:00+01:00").value();
  for (int k = 0; k <= 600; ++k) {
    poses.push_back({{"t", t0 + k}, {"x", 2.0}, {"y", 1.0}, {"yaw", 0.0}});
    points.push_back({{"t", FormatRfc3339(t0 + k)}, {"x", 1.0}, {"y", 1.0}});
  }
  const json dirt =
      json::array({{{"t", t0 + 5}, {"x", 3.1}, {"y", 1.1}, {"score", 9.5}, {"dirty", true}}});
  return expect(send("POST", "/api/v1/missions/m1/poses", "robot", poses.dump(), type), 200,
                "poses") &&
         expect(send("POST", "/api/v1/missions/m1/tracks", "robot",
                     json::array({{{"track_id", 7}, {"points", points}}}).dump(), type),
                200, "tracks") &&
         expect(send("POST", "/api/v1/missions/m1/dirt", "robot", dirt.dump(), type), 200,
                "dirt") &&
         expect(send("POST", "/api/v1/missions/m1/end", "robot", "", ""), 200, "end");
}

// Every route with the roles that may call it (after SeedShop).
inline std::vector<AuthCase> AuthCases() {
  return {
      {"GET", "/api/v1/sites", "", {"robot", "operator", "viewer"}},
      {"POST", "/api/v1/sites", R"({"id":"s2","timezone":"UTC"})", {"operator"}},
      {"GET", "/api/v1/sites/shop", "", {"robot", "operator", "viewer"}},
      {"GET", "/api/v1/sites/shop/missions", "", {"robot", "operator", "viewer"}},
      {"POST", "/api/v1/sites/shop/missions", R"({"id":"m9"})", {"robot"}},
      {"GET", "/api/v1/missions/m1", "", {"robot", "operator", "viewer"}},
      {"POST", "/api/v1/missions/m9/poses", "[]", {"robot"}},
      {"POST", "/api/v1/missions/m9/tracks", "[]", {"robot"}},
      {"POST", "/api/v1/missions/m9/dirt", "[]", {"robot"}},
      {"POST",
       "/api/v1/missions/m9/detections",
       R"({"detector":"lidar","detections":[]})",
       {"robot"}},
      {"POST",
       "/api/v1/missions/m9/frames/scan2d",
       R"({"t":1796637600,"pose":{"x":1,"y":1,"yaw":0},"angle_min":-1,"angle_increment":0.01,)"
       R"("range_min":0.02,"range_max":10,"ranges":[1,1,null]})",
       {"robot"}},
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
      {"GET", "/api/v1/sites/shop/schedule?date=2026-12-07", "", {"operator", "viewer"}},
      {"GET", "/metrics", "", {"operator", "viewer"}},
      {"GET", "/api/v1/missions/m1/tracks/live", "", {"robot", "operator", "viewer"}},
      {"GET", "/api/v1/missions/m1/report.json", "", {"operator", "viewer"}},
      {"GET", "/api/v1/missions/m1/report.html", "", {"operator", "viewer"}},
      {"GET", "/api/v1/models/lidar", "", {"robot", "operator", "viewer"}},
      {"POST", "/api/v1/models/lidar/active", R"({"version":0})", {"operator"}},
      {"POST",
       "/api/v1/perception/scan2d",
       R"({"angle_min":-1,"angle_increment":0.01,"range_min":0.02,"range_max":10,"ranges":[]})",
       {"robot"}},
  };
}

// Bad requests, each with the status and a fragment of the detail it must get (after SeedShop).
inline std::vector<BadInputCase> BadInputCases() {
  return {
      {"POST", "/api/v1/sites", "operator", "{not json", "application/json", 400, "not valid JSON"},
      {"POST", "/api/v1/sites", "operator", R"({"id":"x"})", "application/json", 400,
       "/timezone is missing"},
      {"POST", "/api/v1/sites", "operator", R"({"id":"x","timezone":"Mars/Base"})",
       "application/json", 400, "unknown IANA time zone"},
      {"POST", "/api/v1/sites", "operator", R"({"id":"shop","timezone":"UTC"})", "application/json",
       409, "already exists"},
      {"POST", "/api/v1/sites", "operator", R"({"id":"x","timezone":"UTC"})", "text/plain", 415,
       "application/json"},
      {"POST", "/api/v1/sites/shop/missions", "robot", R"({"id":"m2"})", "application/json", 201,
       ""},
      {"POST", "/api/v1/missions/m2/poses", "robot", R"([{"t":1,"x":"NaN","y":0,"yaw":0}])",
       "application/json", 400, "/0/x must be a finite number"},
      {"POST", "/api/v1/missions/m2/poses", "robot", R"([{"t":1,"x":1e999,"y":0,"yaw":0}])",
       "application/json", 400, "number overflow"},
      {"POST", "/api/v1/missions/m2/poses", "robot", R"({"t":1})", "application/json", 400,
       "must be an array"},
      {"POST", "/api/v1/missions/m2/tracks", "robot",
       R"([{"track_id":1,"points":[{"t":"yesterday","x":0,"y":0}]}])", "application/json", 400,
       "/0/points/0/t must be an RFC 3339 time"},
      {"POST", "/api/v1/missions/m2/dirt", "robot",
       R"([{"t":1,"x":0,"y":0,"score":1,"dirty":"yes"}])", "application/json", 400,
       "/0/dirty must be true or false"},
      {"POST", "/api/v1/missions/nope/poses", "robot", "[]", "application/json", 404, "no mission"},
      {"POST", "/api/v1/missions/m1/poses", "robot", R"([{"t":1,"x":0,"y":0,"yaw":0}])",
       "application/json", 409, "has ended"},
      {"GET", "/api/v1/sites/shop/layers/presence", "viewer", "", "", 400, "exactly one of"},
      {"GET", "/api/v1/sites/shop/layers/presence?slot=noon", "viewer", "", "", 400,
       "unknown slot 'noon'"},
      {"GET", "/api/v1/sites/shop/layers/smell?slot=mon-10", "viewer", "", "", 404,
       "no layer 'smell'"},
      {"GET", "/api/v1/sites/nowhere/layers/presence?slot=mon-10", "viewer", "", "", 404,
       "no site"},
      {"GET", "/api/v1/sites/shop/layers/presence?slot=mon-10&bbox=0,0,1", "viewer", "", "", 400,
       "bbox"},
      {"GET", "/api/v1/sites/shop/layers/presence?slot=mon-10&bbox=-1e5,-1e5,1e5,1e5", "viewer", "",
       "", 422, "more than"},
      {"GET", "/api/v1/sites/shop/heatmaps/presence.png?slot=mon-10&scale=99", "viewer", "", "",
       400, "scale"},
      {"POST", "/api/v1/sites/shop/zones", "operator", R"({"name":"z","polygon":[[0,0],[1,1]]})",
       "application/json", 400, "needs 3 to 1000 vertices"},
      {"POST", "/api/v1/sites/shop/zones", "operator",
       R"({"name":"far","polygon":[[0,0],[1e9,0],[0,1]]})", "application/json", 400,
       "within 100000 m"},
      {"POST", "/api/v1/sites/shop/zones", "operator",
       R"({"name":"a/b","polygon":[[0,0],[1,0],[0,1]]})", "application/json", 400, "without '/'"},
      {"POST", "/api/v1/sites/shop/zones", "operator",
       R"({"name":"z","polygon":[[0,0],[1,"a"],[2,0]]})", "application/json", 400, "/polygon/1"},
      {"DELETE", "/api/v1/sites/shop/zones/nothere", "operator", "", "", 404, "no zone"},
      {"GET", "/api/v1/sites/shop/when-to-clean", "viewer", "", "", 400, "?zone=NAME is required"},
      {"GET", "/api/v1/sites/shop/when-to-clean?zone=roof", "viewer", "", "", 404,
       "no zone 'roof'"},
      {"GET", "/api/v1/sites/shop/when-to-clean?zone=aisle&duration=45min", "viewer", "", "", 400,
       "ISO 8601 duration"},
      {"GET",
       "/api/v1/sites/shop/"
       "when-to-clean?zone=aisle&from=2026-12-07T10:00:00Z&to=2026-12-07T09:00:00Z",
       "viewer", "", "", 400, "end after it starts"},
      {"GET", "/api/v1/sites/shop/where-to-clean?at=tomorrow", "viewer", "", "", 400, "RFC 3339"},
      {"GET", "/api/v1/sites/shop/schedule", "viewer", "", "", 400, "?date=YYYY-MM-DD"},
      {"GET", "/api/v1/sites/shop/schedule?date=2026-02-30", "viewer", "", "", 400,
       "must be a date"},
      {"GET", "/api/v1/sites/shop/schedule?date=2026-12-07&zones=nope", "viewer", "", "", 404,
       "no zone 'nope'"},
      {"GET", "/api/v1/sites/shop/schedule?date=2026-12-07&format=pdf", "viewer", "", "", 400,
       "json or ics"},
      {"POST", "/api/v1/missions/m2/detections", "robot",
       R"({"detector":"sonar","detections":[{"t":1e9,"x":0,"y":0}]})", "application/json", 400,
       "unknown detector 'sonar'; the tracker is configured for: lidar, legs, upper_body"},
      {"POST", "/api/v1/missions/m2/detections", "robot",
       R"({"detector":"legs","detections":[{"t":1e9,"x":0,"y":0}]})", "application/json", 400,
       "needs the sensor pose"},
      {"POST", "/api/v1/missions/m2/detections", "robot",
       R"({"detector":"legs","detections":[{"t":1e9,"range":2,"bearing":0.1}]})",
       "application/json", 400, "/detections/0/sensor is missing"},
      {"POST", "/api/v1/missions/m2/detections", "robot",
       R"({"detector":"lidar","detections":[{"t":1e9,"x":0,"y":0,"range":1,"bearing":0}]})",
       "application/json", 400, "either x and y (map frame) or range and bearing"},
      {"POST", "/api/v1/missions/m2/detections", "robot",
       R"({"detector":"lidar","detections":[{"t":1e9,"x":0,"y":0,"probability":2}]})",
       "application/json", 400, "probability within [0, 1]"},
      {"POST", "/api/v1/missions/m1/detections", "robot",
       R"({"detector":"lidar","detections":[{"t":1e9,"x":0,"y":0}]})", "application/json", 409,
       "has ended"},
      {"GET", "/api/v1/missions/nope/tracks/live", "viewer", "", "", 404, "no mission 'nope'"},
      {"GET", "/api/v1/missions/nope/report.json", "viewer", "", "", 404, "no mission 'nope'"},
      {"POST", "/api/v1/models/lidar/active", "operator", R"({"version":99})", "application/json",
       404, "no lidar-person model version 99"},
      {"POST", "/api/v1/models/lidar/active", "operator", R"({"version":"new"})",
       "application/json", 400, "/version must be a model version"},
      {"POST", "/api/v1/perception/scan2d", "robot",
       R"({"angle_min":-1,"angle_increment":0,"range_min":0,"range_max":10,"ranges":[]})",
       "application/json", 400, "/angle_increment must be positive"},
      {"POST", "/api/v1/perception/scan2d", "robot",
       R"({"angle_min":-1,"angle_increment":0.1,"range_min":0,"range_max":10,"ranges":[1,"x"]})",
       "application/json", 400, "/ranges/1 must be a number or null"},
      {"POST", "/api/v1/perception/scan2d", "robot",
       R"({"angle_min":-1,"angle_increment":0.1,"range_min":0,"range_max":10,"ranges":{}})",
       "application/json", 400, "/ranges must be an array"},
      {"POST", "/api/v1/perception/scan2d", "robot",
       R"({"angle_min":-1,"angle_increment":0.1,"range_min":5,"range_max":1,"ranges":[]})",
       "application/json", 400, "/range_max must be above"},
      {"POST", "/api/v1/missions/m2/frames/scan2d", "robot",
       R"({"t":1796637600,"angle_min":-1,"angle_increment":0.1,"range_min":0,"range_max":9,)"
       R"("ranges":[]})",
       "application/json", 400, "/pose must be an object"},
      {"POST", "/api/v1/missions/nope/frames/scan2d", "robot",
       R"({"t":1796637600,"pose":{"x":0,"y":0,"yaw":0},"angle_min":-1,"angle_increment":0.1,)"
       R"("range_min":0,"range_max":9,"ranges":[]})",
       "application/json", 404, "no mission 'nope'"},
      {"GET", "/api/v1/nothing", "viewer", "", "", 404, "no route"},
      {"GET", "/api/v1/sites/\xff\xfe", "viewer", "", "", 404, "no site"},  // not UTF-8
      {"POST", "/api/v1/missions/m2/poses", "robot", R"([{"t":1,"x":1e9,"y":0,"yaw":0}])",
       "application/json", 400, "more than 100 km"},
      {"POST", "/api/v1/missions/m2/poses", "robot", R"([{"t":1e15,"x":0,"y":0,"yaw":0}])",
       "application/json", 400, "outside 1970-9999"},
      {"GET", "/api/v1/sites/shop/layers/presence?slot=mon-10&bbox=-1e12,-1e12,1e12,1e12", "viewer",
       "", "", 422, "more than"},
      {"GET",
       "/api/v1/sites/shop/when-to-clean?zone=aisle&from=576460752303423488&to=576460752303510000",
       "viewer", "", "", 400, "must be an RFC 3339 time"},
      {"GET",
       "/api/v1/sites/shop/"
       "when-to-clean?zone=aisle&from=2026-12-07T00:00:00Z&to=2026-12-21T00:00:00Z&step=PT1M",
       "viewer", "", "", 400, "20,000 candidate starts"},
  };
}

// Runs the auth matrix; `open_paths` must answer 200 without a token.
inline void RunAuthMatrix(const Send& send) {
  for (const AuthCase& c : AuthCases()) {
    const std::string type = c.body.empty() ? "" : "application/json";
    EXPECT_EQ(send(c.method, c.target, "", c.body, type).status, 401)
        << c.method << " " << c.target;
    EXPECT_EQ(send(c.method, c.target, "bogus", c.body, type).status, 401) << c.target;
    for (const std::string role : {"robot", "operator", "viewer"}) {
      const Reply r = send(c.method, c.target, role, c.body, type);
      if (c.allowed.count(role)) {
        EXPECT_LT(r.status, 400) << role << " " << c.method << " " << c.target << ": " << r.body;
      } else {
        EXPECT_EQ(r.status, 403) << role << " " << c.method << " " << c.target;
        EXPECT_EQ(r.content_type, "application/problem+json") << c.target;
      }
    }
  }
  for (const char* open : {"/healthz", "/readyz", "/api/v1/openapi.yaml"}) {
    EXPECT_EQ(send("GET", open, "", "", "").status, 200) << open;
  }
}

inline void RunBadInputMatrix(const Send& send) {
  for (const BadInputCase& c : BadInputCases()) {
    const Reply r = send(c.method, c.target, c.role, c.body, c.type);
    EXPECT_EQ(r.status, c.status) << c.method << " " << c.target << ": " << r.body;
    if (c.status >= 400 && r.status >= 400) {
      EXPECT_EQ(r.content_type, "application/problem+json") << c.target;
      const auto problem = nlohmann::json::parse(r.body);
      EXPECT_EQ(problem["status"], c.status);
      EXPECT_NE(problem["detail"].get<std::string>().find(c.detail), std::string::npos)
          << c.target << ": " << problem["detail"];
    }
  }
}

}  // namespace cleanmap::testing

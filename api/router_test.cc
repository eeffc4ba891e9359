#include "api/router.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>

#include "api/access_log.h"
#include "api/auth.h"
#include "api/metrics.h"
#include "common/errors.h"
#include "mapstore/map_store.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::api {
namespace {

class RouterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_.path = dir_.File("map.db");
    store_ = std::make_unique<mapstore::MapStore>(config_);
    auth_ = std::make_unique<TokenAuthenticator>(*store_);
    router_ = std::make_unique<Router>(auth_.get(), &metrics_, 64);
    viewer_ = IssueToken(*store_, "viewer", Role::kViewer);
    robot_ = IssueToken(*store_, "robot", Role::kRobot);
    router_->Add({"GET", "/things/{id}.png", {Role::kViewer}, 0, [](const ApiRequest& r) {
                    ApiResponse out;
                    out.body = r.path_params.at("id") + " for " + r.principal->token_name;
                    return out;
                  }});
    router_->Add({"POST", "/things", {}, 0, [](const ApiRequest& r) -> ApiResponse {
                    if (r.body == "boom") throw std::runtime_error("secret stack detail");
                    if (r.body == "bad") throw InvalidInput("bad thing");
                    if (r.body == "gone") throw NotFound("no such thing");
                    return {};
                  }});
  }

  ApiResponse Call(const std::string& method, const std::string& path, std::string body = "",
                   std::string token = "") {
    ApiRequest r;
    r.method = method;
    r.path = path;
    r.body = std::move(body);
    if (!token.empty()) r.headers["authorization"] = "Bearer " + token;
    return router_->Dispatch(r);
  }

  static std::string Detail(const ApiResponse& r) {
    return nlohmann::json::parse(r.body).at("detail").get<std::string>();
  }

  testing::TempDir dir_{"router_test"};
  mapstore::MapStoreConfig config_;
  std::unique_ptr<mapstore::MapStore> store_;
  std::unique_ptr<TokenAuthenticator> auth_;
  Metrics metrics_;
  std::unique_ptr<Router> router_;
  std::string viewer_, robot_;
};

TEST_F(RouterTest, MatchesParametersAndSuffixes) {
  const ApiResponse ok = Call("GET", "/things/42.png", "", viewer_);
  EXPECT_EQ(ok.status, 200);
  EXPECT_EQ(ok.body, "42 for viewer");
  EXPECT_EQ(Call("GET", "/things/42.jpg", "", viewer_).status, 404);
  EXPECT_EQ(Call("GET", "/things/.png", "", viewer_).status, 404);
  EXPECT_EQ(Call("HEAD", "/things/42.png", "", viewer_).status, 200);
  EXPECT_EQ(Call("HEAD", "/things/42.png").status, 401);
  EXPECT_EQ(Call("HEAD", "/things").status, 405);
  const ApiResponse wrong_method = Call("DELETE", "/things/42.png");
  EXPECT_EQ(wrong_method.status, 405);
  EXPECT_EQ(wrong_method.content_type, "application/problem+json");
}

TEST_F(RouterTest, AuthenticationComesBeforeTheHandler) {
  const ApiResponse none = Call("GET", "/things/1.png");
  EXPECT_EQ(none.status, 401);
  EXPECT_EQ(none.content_type, "application/problem+json");
  const auto challenge = [](const ApiResponse& r) {
    for (const auto& [k, v] : r.headers) {
      if (k == "WWW-Authenticate") return v;
    }
    return std::string("(none)");
  };
  // RFC 6750 section 3: no error code when no token came, invalid_token for a bad one.
  EXPECT_EQ(challenge(none), "Bearer realm=\"cleanmap\"");
  EXPECT_EQ(nlohmann::json::parse(none.body)["type"], "/api/v1/problems/missing-token");
  const ApiResponse wrong = Call("GET", "/things/1.png", "", "cm_wrong");
  EXPECT_EQ(wrong.status, 401);
  EXPECT_EQ(challenge(wrong), "Bearer realm=\"cleanmap\", error=\"invalid_token\"");
  EXPECT_EQ(nlohmann::json::parse(wrong.body)["type"], "/api/v1/problems/invalid-token");
  const ApiResponse forbidden = Call("GET", "/things/1.png", "", robot_);
  EXPECT_EQ(forbidden.status, 403);
  EXPECT_NE(Detail(forbidden).find("role viewer; 'robot' is a robot token"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(forbidden.body)["type"], "/api/v1/problems/forbidden-role");
}

TEST_F(RouterTest, TheAccessLogNamesTheRouteAndTheTokenButNeverTheTokenItself) {
  std::ostringstream lines;
  AccessLog log(lines, std::make_shared<FakeClock>(0));
  router_->SetAccessLog(&log);
  Call("GET", "/things/42.png", "", viewer_);
  Call("GET", "/things/42.png");
  Call("POST", "/things", "boom");
  const std::string text = lines.str();
  EXPECT_NE(text.find("method=GET route=/things/{id}.png status=200"), std::string::npos) << text;
  EXPECT_NE(text.find("token=viewer"), std::string::npos) << text;
  EXPECT_NE(text.find("status=401"), std::string::npos) << text;
  EXPECT_NE(text.find("route=/things status=500"), std::string::npos) << text;
  EXPECT_NE(text.find("cause="), std::string::npos) << text;
  EXPECT_EQ(text.find(viewer_), std::string::npos) << "a token reached the log";
  EXPECT_EQ(text.find("/things/42"), std::string::npos) << "a path (not a pattern) was logged";
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
}

// What the headers alone decide comes before a body is read: no route, no token, a role that
// may not call it. A request that may go on gets no answer yet. The scheme is case-insensitive.
TEST_F(RouterTest, RefusalsFromTheHeadersAloneComeBeforeTheBody) {
  auto refuse = [&](const std::string& method, const std::string& path,
                    const std::string& authorization) {
    ApiRequest r;
    r.method = method;
    r.path = path;
    if (!authorization.empty()) r.headers["authorization"] = authorization;
    const auto refusal = router_->RefuseBeforeBody(r);
    return refusal ? refusal->status : 0;
  };
  EXPECT_EQ(refuse("GET", "/things/1.png", ""), 401);
  EXPECT_EQ(refuse("GET", "/things/1.png", "Bearer " + robot_), 403);
  EXPECT_EQ(refuse("GET", "/things/1.png", "Bearer " + viewer_), 0);
  EXPECT_EQ(refuse("GET", "/things/1.png", "bEARER " + viewer_), 0);
  EXPECT_EQ(refuse("GET", "/things/1.png", "Bearer" + viewer_), 401);
  EXPECT_EQ(refuse("GET", "/nowhere", ""), 404);
  EXPECT_EQ(refuse("PUT", "/things", ""), 405);
  EXPECT_EQ(refuse("POST", "/things", ""), 0);  // open to anyone
  EXPECT_EQ(Call("GET", "/things/1.png", "", viewer_).status, 200);
}

TEST_F(RouterTest, FailuresBecomeProblemsWithoutInternals) {
  EXPECT_EQ(Call("POST", "/things", "bad").status, 400);
  EXPECT_EQ(Detail(Call("POST", "/things", "bad")), "bad thing");
  EXPECT_EQ(Call("POST", "/things", "gone").status, 404);
  const ApiResponse boom = Call("POST", "/things", "boom");
  EXPECT_EQ(boom.status, 500);
  EXPECT_EQ(boom.body.find("secret"), std::string::npos);
  EXPECT_EQ(Call("POST", "/things", std::string(65, 'x')).status, 413);
  EXPECT_EQ(router_->MaxBodyFor("POST", "/things"), 64u);
  const std::string metrics = metrics_.RenderPrometheus();
  EXPECT_NE(metrics.find(
                "cleanmap_http_requests_total{route=\"/things\",method=\"POST\",status=\"500\"} 1"),
            std::string::npos)
      << metrics;
}

// A 200 MB CSV field quoted in an error must not come back as a 200 MB answer.
TEST(ProblemTest, EchoedInputIsBoundedAndStaysValidJson) {
  const std::string field(10 << 20, 'x');
  const ApiResponse problem = Problem(400, "Bad request", "bad value '" + field + "\n\xff'");
  EXPECT_LT(problem.body.size(), 2000u);
  const auto parsed = nlohmann::json::parse(problem.body);
  EXPECT_NE(parsed["detail"].get<std::string>().find("bytes in all"), std::string::npos);
  const ApiResponse control = Problem(400, "Bad request", "line\r\nInjected: yes");
  EXPECT_EQ(control.body.find('\n'), std::string::npos);  // escaped by JSON
}

}  // namespace
}  // namespace cleanmap::api

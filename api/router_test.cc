#include "api/router.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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
  bool challenged = false;
  for (const auto& [k, v] : none.headers) challenged |= k == "WWW-Authenticate" && v == "Bearer";
  EXPECT_TRUE(challenged);
  EXPECT_EQ(Call("GET", "/things/1.png", "", "cm_wrong").status, 401);
  const ApiResponse forbidden = Call("GET", "/things/1.png", "", robot_);
  EXPECT_EQ(forbidden.status, 403);
  EXPECT_NE(Detail(forbidden).find("role viewer; 'robot' is a robot token"), std::string::npos);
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

// The real `cleanmap serve` process on a loopback port, spoken to over HTTP: routes and auth,
// limits, restart, SIGTERM and kill -9 right after acknowledged writes.
// Eigen before httplib.h: the resolver header httplib pulls in defines a macro `res`.
#include "perception/floor/image_io.h"
#include "tests/testing/floor_scene.h"
// clang-format off
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
// clang-format on

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <thread>

#include "api/auth.h"
#include "mapstore/map_store.h"
#include "tests/testing/api_matrix.h"
#include "tests/testing/raw_http.h"
#include "tests/testing/server_process.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

using nlohmann::json;

class ServerIntegrationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.File("map.db");
    mapstore::MapStoreConfig config;
    config.path = db_;
    mapstore::MapStore store(config);
    store.CreateSite({"shop", "Shop", "Europe/Rome", 0.2, 60});
    robot_ = api::IssueToken(store, "robot", api::Role::kRobot);
    operator_ = api::IssueToken(store, "operator", api::Role::kOperator);
    viewer_ = api::IssueToken(store, "viewer", api::Role::kViewer);
  }

  static httplib::Headers Auth(const std::string& token) {
    return {{"Authorization", "Bearer " + token}};
  }

  static json Poses(double t0, int n) {
    json poses = json::array();
    for (int k = 0; k < n; ++k) {
      poses.push_back({{"t", t0 + k * 0.1}, {"x", 0.01 * k}, {"y", 1.0}, {"yaw", 0.0}});
    }
    return poses;
  }

  static int ConnectToLoopback(int port) { return testing::ConnectToLoopback(port); }
  static std::string RawReply(int port, const std::string& bytes, size_t segment = 0) {
    return testing::RawReply(port, bytes, segment);
  }
  static std::string ReplyBeforeTheRest(int port, const std::string& bytes) {
    return testing::ReplyBeforeTheRest(port, bytes);
  }
  static int RawStatus(int port, const std::string& bytes) {
    return testing::RawStatus(port, bytes);
  }

  testing::TempDir dir_{"server_test"};
  std::string db_, robot_, operator_, viewer_;
};

TEST_F(ServerIntegrationTest, ServesTheApiWithAuthAndProblems) {
  testing::ServerProcess server(db_);
  httplib::Client http("127.0.0.1", server.port());
  ASSERT_EQ(http.Get("/healthz")->status, 200);
  ASSERT_EQ(http.Get("/readyz")->status, 200);
  auto unauthorized = http.Get("/api/v1/sites");
  EXPECT_EQ(unauthorized->status, 401);
  EXPECT_EQ(unauthorized->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_EQ(unauthorized->get_header_value("WWW-Authenticate"), "Bearer realm=\"cleanmap\"");
  auto bad_token = http.Get("/api/v1/sites", Auth(robot_ + "x"));
  EXPECT_EQ(bad_token->status, 401);
  EXPECT_EQ(bad_token->get_header_value("WWW-Authenticate"),
            "Bearer realm=\"cleanmap\", error=\"invalid_token\"");
  EXPECT_EQ(http.Post("/api/v1/sites", Auth(viewer_), R"({"id":"x","timezone":"UTC"})",
                      "application/json")
                ->status,
            403);
  EXPECT_EQ(json::parse(http.Get("/api/v1/sites", Auth(viewer_))->body)["sites"][0]["id"], "shop");

  auto created =
      http.Post("/api/v1/sites/shop/missions", Auth(robot_), R"({"id":"m1"})", "application/json");
  ASSERT_EQ(created->status, 201) << created->body;
  const double t0 = 1796634000;  // Monday 2026-12-07 10:00 in Rome
  ASSERT_EQ(http.Post("/api/v1/missions/m1/poses", Auth(robot_), Poses(t0, 600).dump(),
                      "application/json")
                ->status,
            200);
  json track = {{"track_id", "p1"}, {"points", json::array()}};
  for (int k = 0; k < 100; ++k) {
    track["points"].push_back({{"t", t0 + k * 0.4}, {"x", 0.05 * k}, {"y", 1.0}});
  }
  ASSERT_EQ(http.Post("/api/v1/missions/m1/tracks", Auth(robot_), json::array({track}).dump(),
                      "application/json")
                ->status,
            200);
  ASSERT_EQ(http.Post("/api/v1/missions/m1/end", Auth(robot_), "", "application/json")->status,
            200);
  auto png = http.Get("/api/v1/sites/shop/heatmaps/passes.png?slot=mon-10", Auth(viewer_));
  ASSERT_EQ(png->status, 200);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  const std::string etag = png->get_header_value("ETag");
  ASSERT_FALSE(etag.empty());
  httplib::Headers revalidate = Auth(viewer_);
  revalidate.emplace("If-None-Match", etag);
  EXPECT_EQ(http.Get("/api/v1/sites/shop/heatmaps/passes.png?slot=mon-10", revalidate)->status,
            304);
  auto missing = http.Get("/api/v1/nowhere", Auth(viewer_));
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(missing->get_header_value("Content-Type"), "application/problem+json");
  auto metrics = http.Get("/metrics", Auth(viewer_));
  ASSERT_EQ(metrics->status, 200);
  EXPECT_NE(metrics->body.find("cleanmap_ingested_samples_total{kind=\"poses\"} 600"),
            std::string::npos)
      << metrics->body;
  EXPECT_NE(metrics->body.find("status=\"304\""), std::string::npos);
  EXPECT_EQ(metrics->get_header_value("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");
  for (const char* family : {"cleanmap_missions_ended_total ",
                             "cleanmap_build_info{version=", "process_resident_memory_bytes ",
                             "process_open_fds ", "process_cpu_seconds_total ", "le=\"10\""}) {
    EXPECT_NE(metrics->body.find(family), std::string::npos) << family << " missing";
  }
  // Prometheus's own checker reads the exposition as a scraper would (and lints its names).
  const std::string file = dir_.File("metrics.txt");
  std::ofstream(file) << metrics->body;
  const int promtool =
      std::system(("promtool check metrics < " + file + " > " + file + ".out 2>&1").c_str());
  std::ifstream verdict(file + ".out");
  const std::string said((std::istreambuf_iterator<char>(verdict)),
                         std::istreambuf_iterator<char>());
  EXPECT_EQ(promtool, 0) << "promtool check metrics: " << said;
  EXPECT_EQ(server.Terminate(), 0);
}

// Detections from two detectors, posted out of order, become live tracks while the mission
// runs and trajectories in the human layers when it ends.
TEST_F(ServerIntegrationTest, DetectionsBecomeLiveTracksAndThenTrajectories) {
  testing::ServerProcess server(db_);
  httplib::Client http("127.0.0.1", server.port());
  ASSERT_EQ(
      http.Post("/api/v1/sites/shop/missions", Auth(robot_), R"({"id":"walk"})", "application/json")
          ->status,
      201);
  const double t0 = 1796634000;  // Monday 2026-12-07 10:00 in Rome
  ASSERT_EQ(http.Post("/api/v1/missions/walk/poses", Auth(robot_), Poses(t0, 200).dump(),
                      "application/json")
                ->status,
            200);
  // Two people walk along y = 3 and y = -3; the lidar sees them at 10 Hz in the map frame, the
  // leg detector at 5 Hz as range and bearing from the robot at (1, 0) facing +y.
  std::vector<std::pair<std::string, json>> frames;
  for (int k = 0; k < 150; ++k) {
    const double s = 0.1 * k;
    json lidar = json::array();
    for (double lane : {3.0, -3.0}) {
      lidar.push_back({{"t", t0 + s}, {"x", -4.0 + 0.6 * s}, {"y", lane}});
    }
    frames.emplace_back("lidar", lidar);
    if (k % 2 == 1) {
      json legs = json::array();
      for (double lane : {3.0, -3.0}) {
        const double dx = -4.0 + 0.6 * s - 1.0, dy = lane;
        legs.push_back({{"t", t0 + s + 0.03},
                        {"range", std::hypot(dx, dy)},
                        {"bearing", std::atan2(dy, dx) - M_PI / 2},
                        {"sensor", {{"x", 1.0}, {"y", 0.0}, {"yaw", M_PI / 2}}}});
      }
      frames.emplace_back("legs", legs);
    }
  }
  // Pairs of frames swap places: the reorder buffer puts them back.
  for (size_t k = 0; k + 1 < frames.size(); k += 2) std::swap(frames[k], frames[k + 1]);
  for (const auto& [detector, detections] : frames) {
    const auto r = http.Post("/api/v1/missions/walk/detections", Auth(robot_),
                             json{{"detector", detector}, {"detections", detections}}.dump(),
                             "application/json");
    ASSERT_EQ(r->status, 200) << r->body;
  }
  const auto live = http.Get("/api/v1/missions/walk/tracks/live", Auth(viewer_));
  ASSERT_EQ(live->status, 200);
  const json tracks = json::parse(live->body);
  ASSERT_EQ(tracks["tracks"].size(), 2u) << live->body;
  for (const auto& t : tracks["tracks"]) {
    EXPECT_NEAR(std::abs(t["y"].get<double>()), 3.0, 0.2);
    EXPECT_NEAR(t["vx"].get<double>(), 0.6, 0.15);
    EXPECT_EQ(t["covariance"].size(), 4u);
  }
  EXPECT_EQ(tracks["frame"], "map");

  const auto ended = http.Post("/api/v1/missions/walk/end", Auth(robot_), "", "application/json");
  ASSERT_EQ(ended->status, 200) << ended->body;
  const json mission = json::parse(ended->body);
  EXPECT_EQ(mission["tracks"], 2) << ended->body;
  EXPECT_TRUE(
      json::parse(http.Get("/api/v1/missions/walk/tracks/live", Auth(viewer_))->body)["tracks"]
          .empty());
  // The walkers passed through the cells around (0, 3) and (0, -3) in mon-10.
  const auto layer = http.Get("/api/v1/sites/shop/layers/passes?mission=walk&bbox=-0.1,2.9,0.1,3.1",
                              Auth(viewer_));
  ASSERT_EQ(layer->status, 200) << layer->body;
  EXPECT_NE(layer->body.find("1"), std::string::npos) << layer->body;
  EXPECT_EQ(server.Terminate(), 0);
}

// Floor frames as multipart/form-data: three frames over a spill go into the mission's dirt
// observations and floor objects; the mission's dirt layer shows the spill when it ends.
TEST_F(ServerIntegrationTest, FloorFramesBecomeTheMissionsDirtLayer) {
  testing::ServerProcess server(db_);
  httplib::Client http("127.0.0.1", server.port());
  ASSERT_EQ(http.Post("/api/v1/sites/shop/missions", Auth(robot_), R"({"id":"scrub"})",
                      "application/json")
                ->status,
            201);
  const double t0 = 1796634000;
  for (int f = 0; f < 3; ++f) {
    testing::FloorSceneConfig s = testing::StandardFloorScene(20 + f);
    s.pose = {0.05 * f, 0.0, 0.0};
    const auto scene = testing::RenderFloorScene(s);
    const json metadata = {{"t", t0 + f}, {"pose", {{"x", s.pose.x}, {"y", 0.0}, {"yaw", 0.0}}}};
    const httplib::MultipartFormDataItems items = {
        {"color", perception::EncodePng(scene.frame.color), "c.png", "image/png"},
        {"depth", perception::EncodePng(scene.frame.depth), "d.png", "image/png"},
        {"metadata", metadata.dump(), "", "application/json"}};
    const auto r = http.Post("/api/v1/missions/scrub/frames/floor", Auth(robot_), items);
    ASSERT_EQ(r->status, 200) << r->body;
    const json body = json::parse(r->body);
    EXPECT_EQ(body["objects"].size(), 2u);
    EXPECT_GT(body["cells_observed"].get<int>(), 20);
  }
  const auto summary = json::parse(http.Get("/api/v1/missions/scrub", Auth(viewer_))->body);
  EXPECT_EQ(summary["floor_objects"], 6);
  EXPECT_EQ(summary["poses"], 3);
  ASSERT_EQ(http.Post("/api/v1/missions/scrub/end", Auth(robot_), "", "application/json")->status,
            200);
  // The spill around (1.1, 0.25): cell (5, 1) of 0.2 m cells is dirty in the mission's layer.
  const auto layer = http.Get(
      "/api/v1/sites/shop/layers/dirt?mission=scrub&bbox=1.05,0.25,1.15,0.35", Auth(viewer_));
  ASSERT_EQ(layer->status, 200) << layer->body;
  EXPECT_NE(layer->body.find("1"), std::string::npos) << layer->body;

  // The stateless route, and bad frames.
  const auto scene = testing::RenderFloorScene(testing::StandardFloorScene());
  const std::string color = perception::EncodePng(scene.frame.color);
  const auto ok = http.Post("/api/v1/perception/floor", Auth(robot_),
                            httplib::MultipartFormDataItems{
                                {"color", color, "c.png", "image/png"},
                                {"depth", perception::EncodePng(scene.frame.depth), "d.png", ""}});
  ASSERT_EQ(ok->status, 200) << ok->body;
  EXPECT_EQ(json::parse(ok->body)["floor"]["frame"], "camera");
  const auto eight_bit = http.Post(
      "/api/v1/perception/floor", Auth(robot_),
      httplib::MultipartFormDataItems{
          {"color", color, "c.png", ""},
          {"depth", perception::EncodePng(perception::MaskImage(640, 480, 7)), "d.png", ""}});
  EXPECT_EQ(eight_bit->status, 400);
  EXPECT_EQ(eight_bit->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_NE(eight_bit->body.find("16-bit single-channel"), std::string::npos) << eight_bit->body;
  const auto zero = http.Post(
      "/api/v1/perception/floor", Auth(robot_),
      httplib::MultipartFormDataItems{
          {"color", color, "c.png", ""},
          {"depth", perception::EncodePng(perception::DepthImage(640, 480)), "d.png", ""}});
  EXPECT_EQ(zero->status, 400);
  EXPECT_NE(zero->body.find("all zero"), std::string::npos) << zero->body;
  const auto missing = http.Post("/api/v1/perception/floor", Auth(robot_),
                                 httplib::MultipartFormDataItems{{"color", color, "c.png", ""}});
  EXPECT_EQ(missing->status, 400);
  EXPECT_NE(missing->body.find("'depth' is missing"), std::string::npos);
  EXPECT_EQ(http.Post("/api/v1/perception/floor", Auth(robot_), "{}", "application/json")->status,
            415);
  EXPECT_EQ(http.Post("/api/v1/perception/floor", Auth(viewer_),
                      httplib::MultipartFormDataItems{{"color", color, "c.png", ""}})
                ->status,
            403);
  EXPECT_EQ(server.Terminate(), 0);
}

// A robot on a poor link delivers an upload in small TCP segments. cpp-httplib 0.11.4's own
// multipart parser refused such bodies ("could not process"); cleanmap parses them itself
// (api/multipart.h), so the answer is the same however the bytes arrive.
TEST_F(ServerIntegrationTest, AFrameUploadInSmallSegmentsGetsTheSameAnswer) {
  testing::ServerProcess server(db_);
  // Small images keep 8-byte segments quick; the floor pipeline answers for them with a 400.
  const perception::DepthImage depth(16, 12, 1500);
  const perception::ColorImage color(16, 12, 90);
  const std::string boundary = "cleanmap-test-boundary";
  auto part = [&](const std::string& name, const std::string& content) {
    return "--" + boundary + "\r\nContent-Disposition: form-data; name=\"" + name +
           "\"; filename=\"" + name + ".png\"\r\nContent-Type: image/png\r\n\r\n" + content +
           "\r\n";
  };
  const std::string body = part("color", perception::EncodePng(color)) +
                           part("depth", perception::EncodePng(depth)) + "--" + boundary + "--\r\n";
  const std::string request =
      "POST /api/v1/perception/floor HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n"
      "Authorization: Bearer " +
      robot_ + "\r\nContent-Type: multipart/form-data; boundary=" + boundary +
      "\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  const std::string at_once = RawReply(server.port(), request);
  const std::string trickled = RawReply(server.port(), request, 8);
  auto detail = [](const std::string& reply) {
    const size_t at = reply.find("\r\n\r\n");
    return at == std::string::npos ? "" : json::parse(reply.substr(at + 4)).value("detail", "");
  };
  ASSERT_EQ(at_once.substr(0, 12), "HTTP/1.1 400") << at_once;
  // The floor pipeline got both images: the parts were split and decoded.
  EXPECT_NE(detail(at_once).find("depth image"), std::string::npos) << at_once;
  EXPECT_EQ(trickled.substr(0, 12), "HTTP/1.1 400") << trickled;
  EXPECT_EQ(detail(trickled), detail(at_once)) << trickled;
  // A body cut short says so.
  const std::string cut = request.substr(0, request.size() - 30);
  const std::string cut_request = cut.substr(0, cut.find("Content-Length: ")) +
                                  "Content-Length: " + std::to_string(body.size() - 30) +
                                  cut.substr(cut.find("\r\n\r\n"));
  const std::string cut_reply = RawReply(server.port(), cut_request, 64);
  EXPECT_NE(detail(cut_reply).find("cut short"), std::string::npos) << cut_reply;
  // Two Content-Types are refused rather than guessing which one holds.
  std::string twice = request;
  twice.insert(twice.find("Content-Type:"), "Content-Type: multipart/form-data; boundary=x\r\n");
  const std::string twice_reply = RawReply(server.port(), twice);
  EXPECT_EQ(twice_reply.substr(0, 12), "HTTP/1.1 400") << twice_reply;
  EXPECT_NE(detail(twice_reply).find("one Content-Type"), std::string::npos) << twice_reply;
  EXPECT_EQ(server.Terminate(), 0);
}

TEST_F(ServerIntegrationTest, LimitsRefuseOversizedAndMalformedRequests) {
  testing::ServerProcess server(db_);
  // A declared 100 MB body is refused from its headers, before a byte of it is read.
  EXPECT_EQ(RawStatus(server.port(),
                      "POST /api/v1/missions/m1/poses HTTP/1.1\r\nHost: x\r\n"
                      "Content-Type: application/json\r\nContent-Length: 100000000\r\n\r\n[]"),
            413);
  EXPECT_EQ(RawStatus(server.port(), "NONSENSE\r\n\r\n"), 400);
  httplib::Client http("127.0.0.1", server.port());
  EXPECT_EQ(http.Get("/healthz")->status, 200);  // and it keeps serving
}

// A chunked body declares no length: it is refused from its headers without a token (while the
// body is still on its way), and with one it is read up to the route's limit and no further. The
// shapes of request smuggling are refused; the bearer scheme is case-insensitive.
TEST_F(ServerIntegrationTest, ChunkedBodiesAreBoundedAndNeedATokenFirst) {
  testing::ServerProcess server(db_);
  const std::string head =
      "POST /api/v1/missions/m1/poses HTTP/1.1\r\nHost: x\r\n"
      "Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n";
  const std::string megabyte_chunk = "100000\r\n" + std::string(1 << 20, ' ') + "\r\n";
  const std::string unauthenticated =
      ReplyBeforeTheRest(server.port(), head + "\r\n" + megabyte_chunk);
  EXPECT_EQ(unauthenticated.substr(0, 12), "HTTP/1.1 401") << unauthenticated;
  std::string five_megabytes = head + "Authorization: Bearer " + robot_ + "\r\n\r\n";
  for (int k = 0; k < 5; ++k) five_megabytes += megabyte_chunk;
  const std::string over = ReplyBeforeTheRest(server.port(), five_megabytes);
  EXPECT_EQ(over.substr(0, 12), "HTTP/1.1 413") << over.substr(0, 300);
  EXPECT_NE(over.find("limit of 4194304 bytes"), std::string::npos) << over.substr(0, 300);
  // Within the limit, a chunked body is a body like any other.
  httplib::Client http("127.0.0.1", server.port());
  ASSERT_EQ(
      http.Post("/api/v1/sites/shop/missions", Auth(robot_), R"({"id":"m1"})", "application/json")
          ->status,
      201);
  const std::string poses = R"([{"t":"2026-12-01T10:00:00Z","x":1,"y":2,"yaw":0}])";
  char size[16];
  std::snprintf(size, sizeof size, "%zx\r\n", poses.size());
  const std::string small =
      head + "Authorization: Bearer " + robot_ + "\r\n\r\n" + size + poses + "\r\n0\r\n\r\n";
  EXPECT_EQ(ReplyBeforeTheRest(server.port(), small).substr(0, 12), "HTTP/1.1 200");
  // Two lengths, a length beside chunked, two tokens, or a body on a GET: refused, and the client
  // is told to close the connection (what follows the headers cannot be trusted as a request).
  const std::string post =
      "POST /api/v1/missions/m1/poses HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + robot_ +
      "\r\nContent-Type: application/json\r\n";
  for (const std::string& ambiguous :
       {post + "Content-Length: 2\r\nContent-Length: 2\r\n\r\n[]",
        post + "Content-Length: 7\r\nTransfer-Encoding: chunked\r\n\r\n2\r\n[]\r\n0\r\n\r\n",
        post + "Authorization: Bearer x\r\nContent-Length: 2\r\n\r\n[]",
        std::string("GET /api/v1/sites HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n"
                    "2\r\n[]\r\n0\r\n\r\n")}) {
    const std::string reply = ReplyBeforeTheRest(server.port(), ambiguous);
    EXPECT_EQ(reply.substr(0, 12), "HTTP/1.1 400") << ambiguous << "\n" << reply;
    EXPECT_NE(reply.find("Connection: close"), std::string::npos) << reply;
  }
  EXPECT_EQ(http.Get("/api/v1/sites", {{"Authorization", "bearer " + viewer_}})->status, 200);
  EXPECT_EQ(http.Get("/healthz")->status, 200);
}

// HEAD is answered as GET is, without the body: /healthz for load balancers, and every GET route.
TEST_F(ServerIntegrationTest, HeadAnswersLikeGetWithoutABody) {
  testing::ServerProcess server(db_);
  const std::string health =
      RawReply(server.port(), "HEAD /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(health.substr(0, 12), "HTTP/1.1 200") << health;
  EXPECT_EQ(health.substr(health.find("\r\n\r\n") + 4), "") << health;
  const std::string sites = RawReply(server.port(),
                                     "HEAD /api/v1/sites HTTP/1.1\r\nHost: x\r\n"
                                     "Authorization: Bearer " +
                                         viewer_ + "\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(sites.substr(0, 12), "HTTP/1.1 200") << sites;
  EXPECT_EQ(RawStatus(server.port(),
                      "HEAD /api/v1/sites HTTP/1.1\r\nHost: x\r\n"
                      "Connection: close\r\n\r\n"),
            401);
}

// 2,600 overlapping ranges once turned the 19 KB page script into a 53 MB response built in
// memory; an API answer came back cut to the range, as a multipart body. Now many ranges get the
// whole file, one range its part, and the API answers whole.
TEST_F(ServerIntegrationTest, RangesCannotAmplifyAResponse) {
  testing::ServerProcess server(db_);
  httplib::Client http("127.0.0.1", server.port());
  const auto whole = http.Get("/app.js");
  ASSERT_EQ(whole->status, 200);
  std::string many = "bytes=0-";
  for (int k = 0; k < 2600; ++k) many += ",0-";
  const auto amplified = http.Get("/app.js", {{"Range", many}});
  EXPECT_EQ(amplified->status, 200);
  EXPECT_EQ(amplified->body.size(), whole->body.size());
  const auto part = http.Get("/app.js", {{"Range", "bytes=0-99"}});
  EXPECT_EQ(part->status, 206);
  EXPECT_EQ(part->body, whole->body.substr(0, 100));
  const auto api =
      http.Get("/api/v1/sites", {{"Authorization", "Bearer " + viewer_}, {"Range", "bytes=0-9"}});
  EXPECT_EQ(api->status, 200);
  EXPECT_TRUE(json::accept(api->body)) << api->body;
}

TEST_F(ServerIntegrationTest, RestartKeepsData) {
  {
    testing::ServerProcess server(db_);
    httplib::Client http("127.0.0.1", server.port());
    ASSERT_EQ(
        http.Post("/api/v1/sites/shop/zones", Auth(operator_),
                  R"({"name":"entrance","polygon":[[0,0],[3,0],[3,2],[0,2]]})", "application/json")
            ->status,
        201);
    EXPECT_EQ(server.Terminate(), 0);
  }
  testing::ServerProcess server(db_);
  httplib::Client http("127.0.0.1", server.port());
  const json zones = json::parse(http.Get("/api/v1/sites/shop/zones", Auth(viewer_))->body);
  ASSERT_EQ(zones["zones"].size(), 1u);
  EXPECT_EQ(zones["zones"][0]["name"], "entrance");
}

TEST_F(ServerIntegrationTest, KillNineRightAfterAcknowledgedWritesLosesNone) {
  int acknowledged = 0;
  for (int round = 0; round < 5; ++round) {
    testing::ServerProcess server(db_);
    httplib::Client http("127.0.0.1", server.port());
    const std::string mission = "k" + std::to_string(round);
    ASSERT_EQ(http.Post("/api/v1/sites/shop/missions", Auth(robot_), json{{"id", mission}}.dump(),
                        "application/json")
                  ->status,
              201);
    for (int batch = 0; batch < 10; ++batch) {
      auto r =
          http.Post("/api/v1/missions/" + mission + "/poses", Auth(robot_),
                    Poses(1796634000 + round * 1000 + batch * 20, 200).dump(), "application/json");
      ASSERT_EQ(r->status, 200);
      acknowledged += 200;
    }
    server.Kill();  // no chance to flush anything after the last acknowledgement
  }
  testing::ServerProcess server(db_);
  httplib::Client http("127.0.0.1", server.port());
  int stored = 0;
  for (int round = 0; round < 5; ++round) {
    const auto r = http.Get("/api/v1/missions/k" + std::to_string(round), Auth(viewer_));
    ASSERT_EQ(r->status, 200);
    stored += json::parse(r->body)["poses"].get<int>();
  }
  EXPECT_EQ(stored, acknowledged);
  server.Kill();
  mapstore::MapStoreConfig config;
  config.path = db_;
  EXPECT_EQ(mapstore::MapStore(config).IntegrityCheck(), "ok");
}

TEST_F(ServerIntegrationTest, SigtermLetsAnInFlightWriteFinish) {
  testing::ServerProcess server(db_);
  httplib::Client http("127.0.0.1", server.port());
  ASSERT_EQ(
      http.Post("/api/v1/sites/shop/missions", Auth(robot_), R"({"id":"late"})", "application/json")
          ->status,
      201);
  const std::string body = Poses(1796634000, 40000).dump();  // ~3 MB, some work to commit
  int status = 0;
  std::thread writer([&] {
    httplib::Client client("127.0.0.1", server.port());
    client.set_read_timeout(30, 0);
    auto r = client.Post("/api/v1/missions/late/poses", Auth(robot_), body, "application/json");
    status = r ? r->status : -1;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_EQ(server.Terminate(), 0);
  writer.join();
  testing::ServerProcess again(db_);
  httplib::Client check("127.0.0.1", again.port());
  const int poses =
      json::parse(check.Get("/api/v1/missions/late", Auth(viewer_))->body)["poses"].get<int>();
  if (status == 200) {
    EXPECT_EQ(poses, 40000);  // acknowledged, so stored
  } else {
    EXPECT_TRUE(poses == 0 || poses == 40000) << "a write is all or nothing";
  }
}

// The same auth and bad-input matrices as api/routes_test.cc, through the real HTTP stack.
TEST(ServerMatrixTest, AuthAndBadInputMatricesOverHttp) {
  testing::TempDir dir("server_matrix");
  const std::string db = dir.File("map.db");
  std::map<std::string, std::string> tokens;
  {
    mapstore::MapStoreConfig config;
    config.path = db;
    mapstore::MapStore store(config);
    for (const auto& [name, role] : {std::pair{"robot", api::Role::kRobot},
                                     {"operator", api::Role::kOperator},
                                     {"viewer", api::Role::kViewer}}) {
      tokens[name] = api::IssueToken(store, name, role);
    }
  }
  tokens["bogus"] = "cm_bogus";
  testing::ServerProcess server(db);
  httplib::Client http("127.0.0.1", server.port());
  const testing::Send send = [&](const std::string& method, const std::string& target,
                                 const std::string& role, const std::string& body,
                                 const std::string& type) {
    httplib::Request request;
    request.method = method;
    request.path = target;
    if (tokens.count(role)) request.set_header("Authorization", "Bearer " + tokens[role]);
    if (!type.empty()) request.set_header("Content-Type", type);
    request.body = body;
    const auto result = http.send(request);
    if (!result) return testing::Reply{};
    return testing::Reply{result->status, result->get_header_value("Content-Type"), result->body};
  };
  ASSERT_TRUE(testing::SeedShop(send));
  testing::RunAuthMatrix(send);
  testing::RunBadInputMatrix(send);
  EXPECT_EQ(server.Terminate(), 0);
}

}  // namespace
}  // namespace cleanmap

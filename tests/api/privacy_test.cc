// What docs/privacy.md promises of images. The forward camera's colour images are used in memory
// and never stored, logged or answered: after frames with colour went through both RGB-D routes
// and the mission ended, none of the colour image's bytes (the PNG, or its pixels' raw runs) is in
// the map store's files, in the access log, or in any answer. Floor images are dropped after
// processing unless the site opts in; then operators, and only they, can fetch and delete them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "api/access_log.h"
#include "api/auth.h"
#include "api/routes.h"
#include "common/clock.h"
#include "mapstore/map_store.h"
#include "perception/floor/image_io.h"
#include "sim/floor_render.h"
#include "sim/forward_camera.h"
#include "sim/ray_cast.h"
#include "tests/testing/api_request.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

using nlohmann::json;

std::string Multipart(const std::vector<std::pair<std::string, std::string>>& parts,
                      const std::string& boundary) {
  std::string body;
  for (const auto& [name, bytes] : parts) {
    const std::string type = name == "metadata" ? "application/json" : "image/png";
    body += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"" + name +
            "\"; filename=\"" + name + "\"\r\nContent-Type: " + type + "\r\n\r\n" + bytes + "\r\n";
  }
  return body + "--" + boundary + "--\r\n";
}

std::string FileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Two walkers in front of the camera, in clothes of their own colours.
sim::ForwardFrame Frame(unsigned seed) {
  sim::World world;
  world.boxes.push_back({{7.8, -10, 0}, {8.2, 10, 3}, 80.0f, true});
  sim::BodyPose pose;
  pose.heading = M_PI;
  world.people.push_back(sim::PersonWithBody(1, 3.2, 0.4, 0.22, 1.75, pose));
  world.people.push_back(sim::PersonWithBody(2, 4.5, -0.8, 0.2, 1.65, pose));
  world.people[0].torso_reflectivity = 85;
  world.people[1].legs_reflectivity = 70;
  Eigen::Isometry3d camera = Eigen::Isometry3d::Identity();
  camera.translation() = Eigen::Vector3d(0.35, 0, 0.55);
  return sim::RenderForwardCamera(world, camera, {}, seed);
}

// Runs of the colour image's raw pixels where people are (not the black of no depth): 8 pixels,
// 24 bytes, from every 16th row of the person's columns.
std::vector<std::string> PixelRuns(const sim::ForwardFrame& frame) {
  std::vector<std::string> runs;
  for (int v = 80; v < frame.color.height - 80; v += 16) {
    for (int u = 200; u + 8 < 420; u += 40) {
      if (frame.depth.At(u, v) == 0 || frame.depth.At(u, v) > 6000) continue;
      const auto* p = frame.color.Row(v) + u * 3;
      runs.emplace_back(reinterpret_cast<const char*>(p), 24);
    }
  }
  return runs;
}

TEST(PrivacyTest, ForwardColourImagesAreNeverStoredLoggedOrAnswered) {
  testing::TempDir dir("privacy");
  std::ostringstream log_text;
  std::vector<std::string> answers;
  std::vector<std::string> colour_pngs, pixel_runs;
  {
    mapstore::MapStoreConfig store_config;
    store_config.path = dir.File("map.db");
    mapstore::MapStore store(store_config);
    api::ApiContext context(store, api::ApiConfig{}, pipeline::PipelineConfig{});
    auto router = api::BuildRouter(context);
    api::AccessLog access_log(log_text, DefaultClock());
    router->SetAccessLog(&access_log);
    const std::string robot = api::IssueToken(store, "robot", api::Role::kRobot);
    const std::string op = api::IssueToken(store, "operator", api::Role::kOperator);
    auto send = [&](const std::string& method, const std::string& target, const std::string& body,
                    const std::string& token, const std::string& type) {
      const auto r = router->Dispatch(testing::MakeRequest(method, target, token, body, type));
      EXPECT_LT(r.status, 300) << target << ": " << r.body;
      answers.push_back(r.body);
      for (const auto& [name, value] : r.headers) answers.push_back(name + ": " + value);
      return r.body;
    };
    send("POST", "/api/v1/sites", R"({"id": "shop", "timezone": "Europe/Rome"})", op,
         "application/json");
    send("POST", "/api/v1/sites/shop/missions", R"({"id": "m1", "start": 1796630000})", robot,
         "application/json");
    int upper_bodies = 0;
    for (unsigned k = 0; k < 4; ++k) {
      const sim::ForwardFrame frame = Frame(k + 1);
      const std::string colour = perception::EncodePng(frame.color);
      colour_pngs.push_back(colour);
      for (auto& run : PixelRuns(frame)) pixel_runs.push_back(std::move(run));
      const std::string depth = perception::EncodePng(frame.depth);
      const json metadata = {{"t", 1796630001.0 + k}, {"pose", {{"x", 0}, {"y", 0}, {"yaw", 0}}}};
      const std::string type = "multipart/form-data; boundary=privacy-42";
      const auto found = json::parse(
          send("POST", "/api/v1/missions/m1/frames/rgbd",
               Multipart({{"depth", depth}, {"color", colour}, {"metadata", metadata.dump()}},
                         "privacy-42"),
               robot, type));
      upper_bodies += static_cast<int>(found["upper_bodies"].size());
      send("POST", "/api/v1/perception/rgbd",
           Multipart({{"depth", depth}, {"color", colour}}, "privacy-42"), robot, type);
    }
    EXPECT_GE(upper_bodies, 6) << "the frames showed the people";  // the test sees something
    send("POST", "/api/v1/missions/m1/end", R"({"end": 1796630010})", robot, "application/json");
    send("GET", "/api/v1/missions/m1/tracks/live", "", op, "");
  }
  ASSERT_GT(pixel_runs.size(), 20u);
  std::vector<std::pair<std::string, std::string>> kept;  // where, what
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    kept.emplace_back(entry.path().filename().string(), FileBytes(entry.path()));
  }
  kept.emplace_back("the access log", log_text.str());
  for (size_t k = 0; k < answers.size(); ++k)
    kept.emplace_back("answer " + std::to_string(k), answers[k]);
  for (const auto& [where, bytes] : kept) {
    for (const std::string& png : colour_pngs) {
      EXPECT_EQ(bytes.find(png.substr(png.size() / 2, 64)), std::string::npos)
          << "a colour PNG is in " << where;
    }
    size_t found = 0;
    for (const std::string& run : pixel_runs) found += bytes.find(run) != std::string::npos;
    EXPECT_EQ(found, 0u) << "colour pixels are in " << where;
  }
}

// Floor frames to a site that keeps none and to one that opted in (PATCH floor_image_days).
class FloorImagePrivacyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    store_config_.path = dir_.File("map.db");
    store_config_.clock = clock_;
    store_ = std::make_unique<mapstore::MapStore>(store_config_);
    context_ =
        std::make_unique<api::ApiContext>(*store_, api::ApiConfig{}, pipeline::PipelineConfig{});
    router_ = api::BuildRouter(*context_);
    robot_ = api::IssueToken(*store_, "robot", api::Role::kRobot);
    operator_ = api::IssueToken(*store_, "operator", api::Role::kOperator);
    viewer_ = api::IssueToken(*store_, "viewer", api::Role::kViewer);
    for (const std::string site : {"shop", "lab"}) {
      Send("POST", "/api/v1/sites", R"({"id": ")" + site + R"(", "timezone": "UTC"})", operator_);
      Send("POST", "/api/v1/sites/" + site + "/missions",
           R"({"id": ")" + site + R"(-1", "start": 1796630000})", robot_);
    }
  }

  api::ApiResponse Send(const std::string& method, const std::string& target,
                        const std::string& body, const std::string& token,
                        const std::string& type = "application/json") {
    return router_->Dispatch(testing::MakeRequest(method, target, token, body, type));
  }
  // One generated floor frame to the mission; returns its colour PNG.
  std::string SendFloorFrame(const std::string& mission, unsigned seed, double t) {
    const auto scene = sim::RenderFloorScene(sim::StandardFloorScene(seed));
    const std::string colour = perception::EncodePng(scene.frame.color);
    const json metadata = {{"t", t}, {"pose", {{"x", 0.1 * seed}, {"y", 0}, {"yaw", 0}}}};
    const auto r = Send("POST", "/api/v1/missions/" + mission + "/frames/floor",
                        Multipart({{"color", colour},
                                   {"depth", perception::EncodePng(scene.frame.depth)},
                                   {"metadata", metadata.dump()}},
                                  "floor-7"),
                        robot_, "multipart/form-data; boundary=floor-7");
    EXPECT_EQ(r.status, 200) << r.body;
    return colour;
  }

  testing::TempDir dir_{"floor_privacy"};
  // A minute after the frames were taken (kept images are kept from when they were taken).
  std::shared_ptr<FakeClock> clock_ = std::make_shared<FakeClock>(1796630060.0);
  mapstore::MapStoreConfig store_config_;
  std::unique_ptr<mapstore::MapStore> store_;
  std::unique_ptr<api::ApiContext> context_;
  std::unique_ptr<api::Router> router_;
  std::string robot_, operator_, viewer_;
};

TEST_F(FloorImagePrivacyTest, FloorImagesAreDroppedUnlessTheSiteOptsIn) {
  ASSERT_EQ(Send("PATCH", "/api/v1/sites/lab", R"({"floor_image_days": 2})", robot_).status, 403);
  const auto patched = Send("PATCH", "/api/v1/sites/lab", R"({"floor_image_days": 2})", operator_);
  ASSERT_EQ(patched.status, 200) << patched.body;
  EXPECT_EQ(json::parse(patched.body)["floor_image_days"], 2);
  EXPECT_EQ(Send("PATCH", "/api/v1/sites/lab", R"({"floor_image_days": 1.5})", operator_).status,
            400);
  const double t = 1796630001;
  std::vector<std::string> dropped = {SendFloorFrame("shop-1", 1, t),
                                      SendFloorFrame("shop-1", 2, t + 1)};
  const std::string kept = SendFloorFrame("lab-1", 3, t);
  SendFloorFrame("lab-1", 4, t + 1);

  EXPECT_EQ(
      json::parse(Send("GET", "/api/v1/sites/shop/floor-images", "", operator_).body)["images"]
          .size(),
      0u);
  const auto listed = Send("GET", "/api/v1/sites/lab/floor-images?mission=lab-1", "", operator_);
  ASSERT_EQ(listed.status, 200) << listed.body;
  const json images = json::parse(listed.body)["images"];
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0]["mission"], "lab-1");
  EXPECT_EQ(images[0]["expires"], "2026-12-09T07:53:21Z");  // taken 2026-12-07T07:53:21Z
  const auto png = Send("GET", images[0]["color"].get<std::string>(), "", operator_);
  ASSERT_EQ(png.status, 200);
  EXPECT_EQ(png.content_type, "image/png");
  EXPECT_EQ(png.body, kept);  // as the robot sent it
  for (const std::string& token : {viewer_, robot_}) {
    EXPECT_EQ(Send("GET", images[0]["color"].get<std::string>(), "", token).status, 403);
    EXPECT_EQ(Send("GET", "/api/v1/sites/lab/floor-images", "", token).status, 403);
  }
  // Another site's path to it, or an id that is no number, finds nothing.
  const std::string id = std::to_string(images[0]["id"].get<int64_t>());
  EXPECT_EQ(
      Send("GET", "/api/v1/sites/shop/floor-images/" + id + "/color.png", "", operator_).status,
      404);
  EXPECT_EQ(Send("GET", "/api/v1/sites/lab/floor-images/1e3/depth.png", "", operator_).status, 404);
  EXPECT_EQ(Send("GET", "/api/v1/sites/lab/floor-images?limit=0", "", operator_).status, 400);
  const json privacy = json::parse(Send("GET", "/api/v1/privacy", "", operator_).body);
  EXPECT_EQ(privacy["floor_camera"]["sites_keeping_images"],
            json::parse(R"([{"site": "lab", "kept_days": 2}])"));

  EXPECT_EQ(Send("DELETE", "/api/v1/sites/lab/floor-images/" + id, "", operator_).status, 204);
  const auto gone = Send("GET", images[0]["depth"].get<std::string>(), "", operator_);
  EXPECT_EQ(gone.status, 404);
  EXPECT_NE(gone.body.find("floor-image-not-found"), std::string::npos) << gone.body;

  // The dropped images are nowhere in the store's files.
  router_.reset();
  context_.reset();
  store_.reset();
  for (const auto& entry : std::filesystem::directory_iterator(dir_.path())) {
    const std::string bytes = FileBytes(entry.path());
    for (const std::string& colour : dropped) {
      EXPECT_EQ(bytes.find(colour.substr(colour.size() / 2, 64)), std::string::npos)
          << "a dropped floor image is in " << entry.path();
    }
  }
}

}  // namespace
}  // namespace cleanmap

// The forward camera's colour images are used in memory and never stored, logged or answered
// (docs/privacy.md): after frames with colour went through both RGB-D routes and the mission
// ended, none of the colour image's bytes (the PNG, or its pixels' raw runs) is in the map
// store's files, in the access log, or in any answer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "api/access_log.h"
#include "api/auth.h"
#include "api/routes.h"
#include "mapstore/map_store.h"
#include "perception/floor/image_io.h"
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

}  // namespace
}  // namespace cleanmap

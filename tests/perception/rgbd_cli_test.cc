// detect-rgbd from files, as a user runs it: PCL's real organised Kinect cloud of five people,
// and a simulated forward-camera frame written as PNGs (16-bit depth, 8-bit colour).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "perception/floor/image_io.h"
#include "sim/forward_camera.h"
#include "sim/ray_cast.h"
#include "tests/testing/run_cli.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

using Cli = testing::CliRun;
using testing::RunCleanmap;

const std::string kFivePeople = "../shared/data/pointclouds/pcl/five_people.pcd";

TEST(RgbdCliTest, FindsTheFivePeopleOfARealCloudAndDrawsThemOnDepthOnly) {
  testing::TempDir dir("rgbd_cli");
  const Cli r = RunCleanmap({"detect-rgbd", kFivePeople, "--draw", dir.File("found.png")});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["upper_bodies"].size(), 5u);
  EXPECT_NEAR(j["intrinsics"]["fx"].get<double>(), 525, 1);  // fitted to the cloud
  EXPECT_NEAR(j["floor"]["camera_height_m"].get<double>(), 1.27, 0.06);
  for (const auto& b : j["upper_bodies"]) {
    EXPECT_LT(b["score"].get<double>(), 0.25);
    EXPECT_GT(b["position"]["z"].get<double>(), 1.6);
  }
  // The picture is the depth image in grey: apart from what is drawn on it, no pixel has a hue,
  // so nothing of the people's colour image is in it.
  const auto picture =
      perception::DecodeColor(perception::ReadFileBytes(dir.File("found.png")), "found");
  ASSERT_EQ(picture.width, 640);
  size_t grey = 0;
  for (size_t k = 0; k < picture.data.size(); k += 3) {
    grey += picture.data[k] == picture.data[k + 1] && picture.data[k + 1] == picture.data[k + 2];
  }
  EXPECT_GT(grey, picture.data.size() / 3 * 95 / 100);
}

TEST(RgbdCliTest, ReadsDepthAndColourImages) {
  testing::TempDir dir("rgbd_cli_png");
  sim::World world;
  world.boxes.push_back({{7.8, -10, 0}, {8.2, 10, 3}, 80.0f, true});
  sim::BodyPose pose;
  pose.heading = M_PI;
  world.people.push_back(sim::PersonWithBody(1, 3.5, -0.2, 0.22, 1.8, pose));
  Eigen::Isometry3d camera = Eigen::Isometry3d::Identity();
  camera.translation() = Eigen::Vector3d(0, 0, 0.55);
  const sim::ForwardFrame frame = sim::RenderForwardCamera(world, camera, {}, 7);
  std::ofstream(dir.File("d.png"), std::ios::binary) << perception::EncodePng(frame.depth);
  std::ofstream(dir.File("c.png"), std::ios::binary) << perception::EncodePng(frame.color);
  const Cli r = RunCleanmap({"detect-rgbd", "--depth", dir.File("d.png"), "--color",
                             dir.File("c.png"), "--intrinsics", "525,525,319.5,239.5"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["upper_bodies"].size(), 1u);
  EXPECT_NEAR(j["upper_bodies"][0]["position"]["z"].get<double>(), 3.4, 0.2);
  EXPECT_NEAR(j["upper_bodies"][0]["position"]["x"].get<double>(), 0.2, 0.1);  // right: +x
  ASSERT_EQ(j["leg_pairs"].size(), 1u);
  EXPECT_GT(j["leg_pairs"][0]["similarity"].get<double>(), 0.8);
}

TEST(RgbdCliTest, BadInputGetsAClearError) {
  const Cli both = RunCleanmap({"detect-rgbd", kFivePeople, "--depth", "d.png"});
  EXPECT_EQ(both.rc, 2);
  EXPECT_NE(both.err.find("either"), std::string::npos) << both.err;
  const Cli flat = RunCleanmap({"detect-rgbd", "../shared/data/pointclouds/pcl/lamppost.pcd"});
  EXPECT_EQ(flat.rc, 2);
  EXPECT_NE(flat.err.find("organised"), std::string::npos) << flat.err;
  const Cli no_camera = RunCleanmap({"detect-rgbd", "--depth", "d.png"});
  EXPECT_EQ(no_camera.rc, 2);
  EXPECT_NE(no_camera.err.find("--intrinsics"), std::string::npos) << no_camera.err;
  const Cli missing = RunCleanmap({"detect-rgbd", "/nonexistent.pcd"});
  EXPECT_EQ(missing.rc, 2);
}

}  // namespace
}  // namespace cleanmap

// detect-floor and eval-dirt from files, as a user runs them: generated floors written as PNG
// (8-bit colour, 16-bit depth, dirt masks), read back through the command line.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "perception/floor/image_io.h"
#include "tests/testing/floor_scene.h"
#include "tests/testing/run_cli.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

void Write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

using Cli = testing::CliRun;
using testing::RunCleanmap;

const std::string kIntrinsics = "525,525,319.5,239.5";

TEST(FloorCliTest, DetectFloorPrintsThePlaneObjectsAndDirt) {
  testing::TempDir dir("floor_cli");
  const auto scene = testing::RenderFloorScene(testing::StandardFloorScene());
  Write(dir.File("c.png"), perception::EncodePng(scene.frame.color));
  Write(dir.File("d.png"), perception::EncodePng(scene.frame.depth));
  const Cli r =
      RunCleanmap({"detect-floor", "--color", dir.File("c.png"), "--depth", dir.File("d.png"),
                   "--intrinsics", kIntrinsics, "--out-mask", dir.File("mask.png")});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["floor"]["camera_height_m"].get<double>(), 0.55, 0.03);
  EXPECT_EQ(j["objects"].size(), 2u);
  EXPECT_GT(j["dirt"]["dirty_blocks"].get<int>(), 10);
  const auto mask = perception::DecodeMask(perception::ReadFileBytes(dir.File("mask.png")), "m");
  EXPECT_EQ(mask.width, 640);

  // Bad input: an 8-bit image as depth, and colour and depth of different sizes.
  Write(dir.File("d8.png"), perception::EncodePng(perception::MaskImage(640, 480, 9)));
  const Cli wrong = RunCleanmap({"detect-floor", "--color", dir.File("c.png"), "--depth",
                                 dir.File("d8.png"), "--intrinsics", kIntrinsics});
  EXPECT_EQ(wrong.rc, 2);
  EXPECT_NE(wrong.err.find("16-bit single-channel"), std::string::npos) << wrong.err;
  Write(dir.File("small.png"), perception::EncodePng(perception::DepthImage(320, 240, 900)));
  const Cli size = RunCleanmap({"detect-floor", "--color", dir.File("c.png"), "--depth",
                                dir.File("small.png"), "--intrinsics", kIntrinsics});
  EXPECT_EQ(size.rc, 2);
  EXPECT_NE(size.err.find("same size"), std::string::npos) << size.err;
  const Cli no_k = RunCleanmap({"detect-floor", "--color", dir.File("c.png"), "--depth",
                                dir.File("d.png"), "--intrinsics", "525,525"});
  EXPECT_EQ(no_k.rc, 2);
}

TEST(FloorCliTest, EvalDirtScoresAFolderOfGeneratedFloors) {
  testing::TempDir dir("eval_dirt");
  std::filesystem::create_directories(dir.path() / "images");
  std::filesystem::create_directories(dir.path() / "masks");
  for (unsigned seed = 1; seed <= 4; ++seed) {
    testing::FloorSceneConfig s = testing::StandardFloorScene(seed);
    s.pose = {0.05 * seed, 0.03 * seed, 0.1 * seed};
    const auto scene = testing::RenderFloorScene(s);
    const std::string name = "f" + std::to_string(seed);
    Write((dir.path() / "images" / (name + ".png")).string(),
          perception::EncodePng(scene.frame.color));
    if (seed % 2 == 0) {  // half with depth: the whole pipeline; half colour only
      Write((dir.path() / "images" / (name + ".depth.png")).string(),
            perception::EncodePng(scene.frame.depth));
    }
    Write((dir.path() / "masks" / (name + ".png")).string(),
          perception::EncodePng(scene.dirt_truth));
  }
  const Cli r = RunCleanmap({"eval-dirt", "--images", dir.File("images"), "--masks",
                             dir.File("masks"), "--intrinsics", kIntrinsics, "--points", "11"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::cout << "eval-dirt: auc " << j["auc"] << " iou " << j["iou"] << "\n";
  EXPECT_EQ(j["images"], 4);
  EXPECT_EQ(j["with_depth"], 2);
  EXPECT_EQ(j["roc"].size(), 11u);
  EXPECT_GT(j["auc"].get<double>(), 0.8);
  EXPECT_GT(j["dirt_pixels"].get<int>(), 1000);
  std::filesystem::remove(dir.path() / "masks" / "f3.png");
  const Cli missing =
      RunCleanmap({"eval-dirt", "--images", dir.File("images"), "--masks", dir.File("masks")});
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.err.find("no mask"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace cleanmap

#include "server/cli.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "tests/testing/temp_dir.h"

namespace cleanmap::server {
namespace {

class CliTest : public ::testing::Test {
 protected:
  int Run(std::vector<std::string> args) {
    out_.str("");
    err_.str("");
    return RunCli(args, out_, err_);
  }
  std::string Write(const std::string& name, const std::string& text) {
    const auto path = dir_.File(name);
    std::ofstream(path) << text;
    return path;
  }

  testing::TempDir dir_{"cli_test"};
  std::string db_ = dir_.File("map.db");
  std::ostringstream out_, err_;
};

TEST_F(CliTest, CreateImportAndPrintALayer) {
  ASSERT_EQ(Run({"site", "create", "--db", db_, "--id", "mall", "--timezone", "Europe/Rome"}), 0)
      << err_.str();
  EXPECT_EQ(Run({"site", "create", "--db", db_, "--id", "mall", "--timezone", "Europe/Rome"}), 4);
  EXPECT_NE(err_.str().find("already exists"), std::string::npos);
  // Monday 2026-12-07 10:00-10:00:02 Rome: one person walks 0.4 m along +x.
  const auto tracks = Write("tracks.csv",
                            "track_id,t,x,y\n1,2026-12-07T10:00:00+01:00,0.1,0.1\n"
                            "1,2026-12-07T10:00:02+01:00,0.5,0.1\n");
  ASSERT_EQ(Run({"import", "--db", db_, "--site", "mall", "--mission", "m1", "--tracks", tracks}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("1 tracks, 2 track points"), std::string::npos) << out_.str();
  ASSERT_EQ(Run({"layer", "--db", db_, "--site", "mall", "--layer", "person_seconds", "--slot",
                 "mon-10"}),
            0)
      << err_.str();
  // Cells (0,0), (1,0), (2,0): 0.5 s, 1 s, 0.5 s.
  EXPECT_EQ(out_.str(), "x,y,value\n0.1,0.1,0.5\n0.3,0.1,1\n0.5,0.1,0.5\n");
  ASSERT_EQ(Run({"layer", "--db", db_, "--site", "mall", "--layer", "presence", "--mission", "m1",
                 "--format", "json"}),
            0);
  EXPECT_NE(out_.str().find("\"layer\":\"presence\""), std::string::npos);
  EXPECT_NE(out_.str().find("\"value\":0.5"), std::string::npos) << out_.str();  // 1 s of 2 s
}

TEST_F(CliTest, BadRowsNameFileAndLineAndStoreNothing) {
  ASSERT_EQ(Run({"site", "create", "--db", db_, "--id", "s", "--timezone", "UTC"}), 0);
  const auto tracks = Write("tracks.csv", "track_id,t,x,y\n1,10,0,0\n1,11,0,0\n");
  const auto poses = Write("poses.csv", "t,x,y,yaw\n10,0,0,0\n11,zero,0,0\n");
  EXPECT_EQ(Run({"import", "--db", db_, "--site", "s", "--mission", "m", "--tracks", tracks,
                 "--poses", poses}),
            2);
  EXPECT_NE(err_.str().find("poses.csv:3: column x: 'zero' is not a number"), std::string::npos)
      << err_.str();
  ASSERT_EQ(Run({"layer", "--db", db_, "--site", "s", "--layer", "passes", "--mission", "m"}), 3);
  EXPECT_NE(err_.str().find("no mission 'm'"), std::string::npos) << err_.str();
}

TEST_F(CliTest, DetectsHumansInCloudFiles) {
  ASSERT_EQ(Run({"detect-humans", "../shared/data/pointclouds/fast_gicp/251370668.pcd",
                 "../shared/data/pointclouds/kitti/000000_Pedestrian_0.bin"}),
            0)
      << err_.str();
  std::istringstream lines(out_.str());
  std::string first, second;
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_NE(first.find("\"detections\":[{"), std::string::npos) << first;
  EXPECT_NE(first.find("\"layout\":\"flobot71\""), std::string::npos);
  EXPECT_NE(second.find("\"points\":377"), std::string::npos) << second;
  ASSERT_EQ(Run({"detect-humans", "--candidates", "--threshold", "0.9",
                 "../shared/data/pointclouds/fast_gicp/251370668.pcd"}),
            0);
  EXPECT_NE(out_.str().find("\"features\":["), std::string::npos);
  // The 61-feature model with its layout works; with the 71 layout it is refused.
  const std::string online = "../shared/data/svm_pedestrian/online_learning/pedestrian.";
  EXPECT_EQ(
      Run({"detect-humans", "--model", online + "model", "--range", online + "range", "--layout",
           "online61", "../shared/data/pointclouds/kitti/000000_Pedestrian_0.bin"}),
      0)
      << err_.str();
  EXPECT_EQ(Run({"detect-humans", "--model", online + "model", "--range", online + "range",
                 "../shared/data/pointclouds/kitti/000000_Pedestrian_0.bin"}),
            2);
  EXPECT_NE(err_.str().find("61 features, but the chosen feature layout has 71"),
            std::string::npos);
  EXPECT_EQ(Run({"detect-humans", Write("x.pcd", "garbage")}), 2);
  EXPECT_NE(err_.str().find("not a PCD file"), std::string::npos) << err_.str();
}

TEST_F(CliTest, ExplainsMistakes) {
  EXPECT_EQ(Run({}), 2);
  EXPECT_EQ(Run({"frobnicate"}), 2);
  EXPECT_NE(err_.str().find("unknown command"), std::string::npos);
  EXPECT_EQ(Run({"site", "create", "--db", db_, "--id", "s"}), 2);
  EXPECT_NE(err_.str().find("missing required option --timezone"), std::string::npos);
  ASSERT_EQ(Run({"site", "create", "--db", db_, "--id", "s", "--timezone", "UTC"}), 0);
  EXPECT_EQ(Run({"layer", "--db", db_, "--site", "s", "--layer", "passes", "--slot", "noon"}), 2);
  EXPECT_NE(err_.str().find("unknown slot 'noon' (expected e.g. mon-00)"), std::string::npos);
  EXPECT_EQ(Run({"layer", "--db", db_, "--site", "s", "--layer", "smell", "--slot", "mon-00"}), 2);
  EXPECT_EQ(Run({"layer", "--db", db_, "--site", "s", "--layer", "passes", "--bogus", "1"}), 2);
  EXPECT_NE(err_.str().find("unknown option --bogus"), std::string::npos);
}

TEST_F(CliTest, TrackWithAConfigUsesItsDetectorsIncludingRangeAndBearing) {
  // One person walking along y = 2 at 0.5 m/s, seen by a position detector and by a range and
  // bearing detector at the origin facing +x.
  std::string csv = "t,detector,x,y,sensor_x,sensor_y,sensor_yaw\n";
  for (int k = 0; k < 80; ++k) {
    const double t = 1000 + 0.1 * k, x = 0.5 * 0.1 * k;
    csv += std::to_string(t) + ",lidar," + std::to_string(x) + ",2,,,\n";
    if (k % 2 == 0) csv += std::to_string(t + 0.05) + ",legs," + std::to_string(x) + ",2,0,0,0\n";
  }
  const auto detections = Write("det.csv", csv);
  const auto config = Write("config.json", R"({"tracker": {"detectors": [
      {"name": "lidar", "noise_std": [0.1, 0.1]},
      {"name": "legs", "model": "polar", "noise_std": [0.1, 0.05]}]}})");
  ASSERT_EQ(Run({"track", "--detections", detections, "--config", config, "--out",
                 dir_.File("tracks.csv")}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("\"tracks\":1"), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("\"frames\":120"), std::string::npos) << out_.str();
  // Without sensor columns the polar detector cannot be used.
  const auto no_sensor = Write("det2.csv", "t,detector,x,y\n1000,legs,1,2\n");
  EXPECT_NE(
      Run({"track", "--detections", no_sensor, "--config", config, "--out", dir_.File("t2.csv")}),
      0);
  EXPECT_NE(err_.str().find("measures range and bearing"), std::string::npos) << err_.str();
}

}  // namespace
}  // namespace cleanmap::server

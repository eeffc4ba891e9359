#include "server/cli.h"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mapstore/map_store.h"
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

TEST_F(CliTest, SitesAreCreatedWithTheirOpeningHours) {
  ASSERT_EQ(Run({"site", "create", "--db", db_, "--id", "shop", "--timezone", "Europe/Rome",
                 "--opening-hours", "mon-sat 08:00-21:00; sun 09:00-13:00"}),
            0)
      << err_.str();
  EXPECT_EQ(Run({"site", "create", "--db", db_, "--id", "late", "--timezone", "UTC",
                 "--opening-hours", "mon-sat 08:00-21:00; sun 13:00-09:00"}),
            2);
  EXPECT_NE(err_.str().find("\"sun 13:00-09:00\" is not"), std::string::npos) << err_.str();
  mapstore::MapStoreConfig config;
  config.path = db_;
  mapstore::MapStore store(config);
  const auto hours = store.GetSite("shop").opening_hours;
  ASSERT_TRUE(hours.has_value());
  EXPECT_EQ(maps::FormatWeeklyHours(*hours),
            (std::vector<std::string>{"mon-sat 08:00-21:00", "sun 09:00-13:00"}));
  EXPECT_FALSE(store.FindSite("late").has_value());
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
  EXPECT_NE(err_.str().find("site create|list"), std::string::npos) << err_.str();  // the usage
  EXPECT_EQ(Run({"frobnicate"}), 2);
  EXPECT_NE(err_.str().find("unknown command 'frobnicate'"), std::string::npos) << err_.str();
  EXPECT_EQ(Run({"site", "create", "--db", db_, "--id", "s"}), 2);
  EXPECT_NE(err_.str().find("--timezone is required"), std::string::npos) << err_.str();
  EXPECT_EQ(Run({"site", "create", "--db", db_, "--id", "s", "--timezone"}), 2);  // no value
  ASSERT_EQ(Run({"site", "create", "--db", db_, "--id", "s", "--timezone", "UTC"}), 0);
  EXPECT_EQ(Run({"layer", "--db", db_, "--site", "s", "--layer", "passes", "--slot", "noon"}), 2);
  EXPECT_NE(err_.str().find("unknown slot 'noon' (expected e.g. mon-00)"), std::string::npos);
  EXPECT_EQ(Run({"layer", "--db", db_, "--site", "s", "--layer", "smell", "--slot", "mon-00"}), 2);
  EXPECT_EQ(Run({"layer", "--db", db_, "--site", "s", "--layer", "passes", "--bogus", "1"}), 2);
  EXPECT_NE(err_.str().find("--bogus"), std::string::npos) << err_.str();
  // A command without positional arguments refuses them instead of ignoring them.
  EXPECT_EQ(Run({"site", "list", "--db", db_, "stray.csv"}), 2);
  EXPECT_NE(err_.str().find("stray.csv"), std::string::npos) << err_.str();
  EXPECT_EQ(Run({"site", "--db", db_}), 2);  // a noun without its verb
}

TEST_F(CliTest, TokensCanBeScopedToARobotAndSites) {
  ASSERT_EQ(Run({"token", "create", "--db", db_, "--name", "north-1", "--role", "robot", "--robot",
                 "flobot-1", "--sites", "shop,depot"}),
            0)
      << err_.str();
  EXPECT_EQ(out_.str().rfind("cm_", 0), 0u);
  ASSERT_EQ(Run({"token", "create", "--db", db_, "--name", "gateway", "--role", "robot"}), 0);
  EXPECT_EQ(Run({"token", "create", "--db", db_, "--name", "op", "--role", "operator", "--robot",
                 "flobot-1"}),
            2);
  ASSERT_EQ(Run({"token", "list", "--db", db_}), 0);
  EXPECT_NE(out_.str().find("name,role,created,revoked,robot,sites\n"), std::string::npos);
  EXPECT_NE(out_.str().find(",no,flobot-1,shop depot\n"), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("gateway,robot,"), std::string::npos);
  EXPECT_NE(out_.str().find(",no,*,*\n"), std::string::npos) << out_.str();
}

// Found by the adversarial probe (issue 19): each of these aborted with "terminate called".
TEST_F(CliTest, UnusableFilesAndAddressesAreClearErrorsNotAborts) {
  std::filesystem::create_directories(dir_.File("folder.pcd"));
  std::filesystem::create_symlink("/dev/zero", dir_.File("zero.pcd"));
  const std::string huge = dir_.File("huge.pcd");
  std::ofstream(huge).close();
  std::filesystem::resize_file(huge, uintmax_t{8} << 30);  // sparse: takes no disk
  for (const auto& [file, says] : {std::pair{dir_.File("folder.pcd"), "not a regular file"},
                                   std::pair{dir_.File("zero.pcd"), "not a regular file"},
                                   std::pair{huge, "8589934592 bytes; at most"}}) {
    EXPECT_EQ(Run({"detect-humans", file}), 2) << file;
    EXPECT_NE(err_.str().find(says), std::string::npos) << err_.str();
  }
  // A port someone else holds.
  const int holder = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(holder, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::listen(holder, 1), 0);
  socklen_t length = sizeof address;
  ::getsockname(holder, reinterpret_cast<sockaddr*>(&address), &length);
  const std::string port = std::to_string(ntohs(address.sin_port));
  EXPECT_EQ(Run({"serve", "--db", db_, "--port", port}), 1);
  EXPECT_NE(err_.str().find("cannot listen on 127.0.0.1:" + port + ": Address already in use"),
            std::string::npos)
      << err_.str();
  ::close(holder);
  const std::map<std::string, std::string> configs = {
      {R"({"http": {"bind": "999.1.1.1", "port": 0}})", "cannot listen on 999.1.1.1:0"},
      {R"({"http": {"web_root": "/", "port": 0}})", "is the filesystem's root"},
      {R"({"http": {"web_root": "/no/such/folder", "port": 0}})", "is not a folder"}};
  for (const auto& [config, says] : configs) {
    EXPECT_EQ(Run({"serve", "--db", db_, "--config", Write("config.json", config)}), 1) << config;
    EXPECT_NE(err_.str().find(says), std::string::npos) << err_.str();
  }
}

TEST_F(CliTest, HelpAndVersionComeFromTheParser) {
  ASSERT_EQ(Run({"--help"}), 0);
  for (const char* command :
       {"site", "import", "layer", "heatmap", "serve", "replay", "sim", "detect-humans", "track",
        "detect-floor", "detect-rgbd", "token", "report"}) {
    EXPECT_NE(out_.str().find(command), std::string::npos) << command;
  }
  ASSERT_EQ(Run({"heatmap", "--help"}), 0);
  EXPECT_NE(out_.str().find("--scale"), std::string::npos) << out_.str();
  EXPECT_NE(out_.str().find("pixels per cell"), std::string::npos) << out_.str();
  ASSERT_EQ(Run({"token", "create", "--help"}), 0);
  EXPECT_NE(out_.str().find("robot, operator or viewer"), std::string::npos) << out_.str();
  ASSERT_EQ(Run({"--version"}), 0);
  EXPECT_EQ(out_.str(), std::string(CLEANMAP_TEST_VERSION) + "\n");
}

TEST_F(CliTest, OptionsMayBeJoinedToTheirValues) {
  ASSERT_EQ(Run({"site", "create", "--db=" + db_, "--id=lobby", "--timezone=Europe/Rome",
                 "--slot-minutes=30"}),
            0)
      << err_.str();
  EXPECT_NE(out_.str().find("30-minute slots"), std::string::npos) << out_.str();
  ASSERT_EQ(Run({"site", "list", "--db=" + db_}), 0);
  EXPECT_NE(out_.str().find("lobby,lobby,Europe/Rome,0.2,30"), std::string::npos) << out_.str();
}

// A mistyped --db must not leave an empty database behind for the next command to find.
TEST_F(CliTest, ReadOnlyCommandsNeverCreateADatabase) {
  const std::string typo = dir_.File("mpa.db");
  const std::vector<std::vector<std::string>> commands = {
      {"site", "list", "--db", typo},
      {"token", "list", "--db", typo},
      {"token", "revoke", "--db", typo, "--name", "x"},
      {"layer", "--db", typo, "--site", "s", "--layer", "passes", "--slot", "mon-00"},
      {"heatmap", "--db", typo, "--site", "s", "--layer", "passes", "--slot", "mon-00", "--out",
       dir_.File("h.png")},
      {"report", "--db", typo, "--site", "s", "--date", "2026-12-07", "--out", dir_.File("r")},
      {"export-map", "--db", typo, "--site", "s", "--out", dir_.File("m")},
      {"eval-presence", "--db", typo, "--site", "s"},
      {"eval-people", "--db", typo, dir_.File("log")},
      {"backup", "--db", typo, "--out", dir_.File("b.db")}};
  for (const auto& command : commands) {
    EXPECT_EQ(Run(command), 3) << command[0] << ": " << err_.str();
    EXPECT_NE(err_.str().find("no such database '" + typo + "'"), std::string::npos) << err_.str();
    EXPECT_FALSE(std::filesystem::exists(typo)) << command[0];
  }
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
  const auto summary = nlohmann::json::parse(out_.str());
  EXPECT_EQ(summary["filter"], "ukf");
  EXPECT_EQ(summary["detectors"].size(), 2u);
  // What the run reports is what the config chose, not the command line's defaults.
  const auto particle = Write("pf.json", R"({"tracker": {"filter": "pf", "detectors": [
      {"name": "lidar", "noise_std": [0.1, 0.1], "association": "nnjpda"}]}})");
  const auto lidar_only = Write("det3.csv", "t,detector,x,y\n1000,lidar,1,2\n1000.1,lidar,1,2\n");
  ASSERT_EQ(Run({"track", "--detections", lidar_only, "--config", particle, "--out",
                 dir_.File("t3.csv")}),
            0)
      << err_.str();
  const auto chosen = nlohmann::json::parse(out_.str());
  EXPECT_EQ(chosen["filter"], "pf") << out_.str();
  EXPECT_EQ(chosen["detectors"][0]["association"], "nnjpda") << out_.str();
  EXPECT_EQ(Run({"track", "--detections", lidar_only, "--config", particle, "--filter", "ekf",
                 "--out", dir_.File("t4.csv")}),
            2);
  // Without sensor columns the polar detector cannot be used.
  const auto no_sensor = Write("det2.csv", "t,detector,x,y\n1000,legs,1,2\n");
  EXPECT_NE(
      Run({"track", "--detections", no_sensor, "--config", config, "--out", dir_.File("t2.csv")}),
      0);
  EXPECT_NE(err_.str().find("measures range and bearing"), std::string::npos) << err_.str();
}

}  // namespace
}  // namespace cleanmap::server

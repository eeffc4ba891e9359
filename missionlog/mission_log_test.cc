#include "missionlog/mission_log.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/errors.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::missionlog {
namespace {

using nlohmann::json;

class MissionLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    MissionLogInfo info;
    info.site = {
        "shop", "Shop", "Europe/Rome",
        0.2,    30,     maps::ParseWeeklyHours({"mon-sat 08:00-21:00", "sun 09:00-13:00"})};
    info.mission_id = "m1";
    info.robot = "flobot-1";
    info.start_t = 1796634000;
    info.end_t = 1796634060;
    info.lidar_mount.translation = {0.3, 0.0, 1.1};
    info.floor_mount.pitch = 0.87;
    info.floor_intrinsics = {300, 301, 160, 120};
    info.laser_mount = geometry::Extrinsics{};
    info.zones = {{"entrance", {{0, 0}, {4, 0}, {4, 3}}}};
    WriteMissionInfo(dir_.path(), info);
    Write("poses.csv", "t,x,y,yaw\n1796634000,1,2,0.5\n1796634001,1.5,2,0.5\n");
  }
  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_.path() / name) << text;
  }
  // Replaces mission.json with `edit` applied to what WriteMissionInfo wrote.
  template <typename Edit>
  void EditInfo(Edit edit) {
    json j = json::parse(std::ifstream(dir_.path() / "mission.json"));
    edit(j);
    Write("mission.json", j.dump());
  }
  std::string ErrorOf() {
    try {
      ReadMissionLog(dir_.path());
    } catch (const InvalidInput& e) {
      return e.what();
    }
    return "(read without an error)";
  }

  MissionLogInfo ReadInfoForTest() {
    Write("rgbd/index.csv", "t,depth\n");  // readable while the camera is missing
    MissionLogInfo info = ReadMissionLog(dir_.path()).info;
    Write("rgbd/index.csv", "t,depth\n1796634000.5,000000.depth.png\n");
    return info;
  }

  testing::TempDir dir_{"mission_log"};
};

TEST_F(MissionLogTest, ReadsBackWhatWasWritten) {
  const MissionLog log = ReadMissionLog(dir_.path());
  EXPECT_EQ(log.info.site.timezone, "Europe/Rome");
  EXPECT_EQ(log.info.site.slot_minutes, 30);
  ASSERT_TRUE(log.info.site.opening_hours.has_value());
  EXPECT_TRUE(log.info.site.opening_hours->Contains(6 * 86400 + 10 * 3600));  // Sunday 10:00
  EXPECT_FALSE(log.info.site.opening_hours->Contains(6 * 86400 + 14 * 3600));
  EXPECT_EQ(log.info.mission_id, "m1");
  EXPECT_EQ(log.info.robot, "flobot-1");
  EXPECT_DOUBLE_EQ(log.info.end_t - log.info.start_t, 60);
  EXPECT_DOUBLE_EQ(log.info.lidar_mount.translation.z(), 1.1);
  EXPECT_DOUBLE_EQ(log.info.floor_intrinsics.fy, 301);
  ASSERT_TRUE(log.info.laser_mount.has_value());
  ASSERT_EQ(log.poses.size(), 2u);
  EXPECT_DOUBLE_EQ(log.poses[1].x, 1.5);
  ASSERT_EQ(log.info.zones.size(), 1u);
  EXPECT_EQ(log.info.zones[0].name, "entrance");
  ASSERT_EQ(log.info.zones[0].polygon.size(), 3u);
  EXPECT_DOUBLE_EQ(log.info.zones[0].polygon[2].y, 3);
}

// Found by fuzz/fuzz_mission_logs: members of the wrong type let nlohmann's type_error out, and
// a huge slot length was converted to int (undefined behaviour). Each is now a clear
// InvalidInput naming the file and the member.
TEST_F(MissionLogTest, MembersOfTheWrongTypeAreClearErrors) {
  EditInfo([](json& j) { j["format"] = 1; });
  EXPECT_NE(ErrorOf().find("\"format\" must be"), std::string::npos) << ErrorOf();
  SetUp();
  EditInfo([](json& j) { j["version"] = "1"; });
  EXPECT_NE(ErrorOf().find("unsupported version"), std::string::npos) << ErrorOf();
  SetUp();
  EditInfo([](json& j) { j["lidar"] = 5; });
  EXPECT_NE(ErrorOf().find("lidar.mount.x must be a finite number"), std::string::npos)
      << ErrorOf();
  SetUp();
  EditInfo([](json& j) { j["floor_camera"]["intrinsics"] = json::array({1, 2}); });
  EXPECT_NE(ErrorOf().find("floor_camera.intrinsics.fx"), std::string::npos) << ErrorOf();
  SetUp();
  EditInfo([](json& j) { j["mission"]["robot"] = 7; });
  EXPECT_NE(ErrorOf().find("mission.robot must be a string"), std::string::npos) << ErrorOf();
  SetUp();
  EditInfo([](json& j) { j["site"]["name"] = json::object(); });
  EXPECT_NE(ErrorOf().find("site.name must be a string"), std::string::npos) << ErrorOf();
  SetUp();
  EditInfo([](json& j) { j["site"]["slot_minutes"] = 1e300; });
  EXPECT_NE(ErrorOf().find("slot_minutes must be a whole number"), std::string::npos) << ErrorOf();
  SetUp();
  EditInfo([](json& j) { j["site"]["slot_minutes"] = 7.5; });
  EXPECT_NE(ErrorOf().find("slot_minutes must be a whole number"), std::string::npos) << ErrorOf();
  SetUp();
  EditInfo([](json& j) { j["site"]["zones"] = json::array({{{"name", "a"}, {"polygon", 3}}}); });
  EXPECT_NE(ErrorOf().find("site.zones[0].polygon must be an array"), std::string::npos)
      << ErrorOf();
  SetUp();
  EditInfo([](json& j) { j["site"]["opening_hours"] = json::array({"sunday 09:00-13:00"}); });
  EXPECT_NE(ErrorOf().find("site.opening_hours: \"sunday 09:00-13:00\" is not"), std::string::npos)
      << ErrorOf();
  SetUp();
  EditInfo([](json& j) { j["site"]["opening_hours"] = "mon 08:00-12:00"; });
  EXPECT_NE(ErrorOf().find("site.opening_hours must be a list"), std::string::npos) << ErrorOf();
  SetUp();
  EditInfo([](json& j) { j["site"]["opening_hours"] = nullptr; });  // not known: fine
  EXPECT_FALSE(ReadMissionLog(dir_.path()).info.site.opening_hours.has_value());
  SetUp();
  EditInfo([](json& j) { j["site"] = "shop"; });
  EXPECT_NE(ErrorOf().find("site.id must be a string"), std::string::npos) << ErrorOf();
  EXPECT_NE(ErrorOf().find("mission.json"), std::string::npos) << ErrorOf();
}

// The forward camera's depth frames, and its mount and intrinsics, which they need.
TEST_F(MissionLogTest, ForwardCameraFramesNeedTheCamera) {
  EXPECT_FALSE(ReadMissionLog(dir_.path()).info.rgbd_mount.has_value());
  std::filesystem::create_directories(dir_.path() / "rgbd");
  Write("rgbd/index.csv", "t,depth\n1796634000.5,000000.depth.png\n");
  EXPECT_NE(ErrorOf().find("rgbd/index.csv needs forward_camera"), std::string::npos) << ErrorOf();
  MissionLogInfo info = ReadInfoForTest();
  info.rgbd_mount = geometry::Extrinsics{Eigen::Vector3d(0.35, 0, 0.55)};
  info.rgbd_intrinsics = {262.5, 262.5, 159.5, 119.5};
  WriteMissionInfo(dir_.path(), info);
  const MissionLog log = ReadMissionLog(dir_.path());
  ASSERT_EQ(log.rgbd.size(), 1u);
  EXPECT_EQ(log.rgbd[0].depth, "000000.depth.png");
  EXPECT_DOUBLE_EQ(log.rgbd[0].t, 1796634000.5);
  ASSERT_TRUE(log.info.rgbd_mount.has_value());
  EXPECT_DOUBLE_EQ(log.info.rgbd_mount->translation.z(), 0.55);
  EXPECT_DOUBLE_EQ(log.info.rgbd_intrinsics.cx, 159.5);
  EditInfo([](json& j) { j["forward_camera"]["intrinsics"] = "525"; });
  EXPECT_NE(ErrorOf().find("forward_camera.intrinsics.fx"), std::string::npos) << ErrorOf();
}

TEST_F(MissionLogTest, BadIndexFilesNameTheFileAndLine) {
  Write("poses.csv", "t,x,y,yaw\n1796634000,1,2,0.5\n1796634001,oops,2,0.5\n");
  EXPECT_NE(ErrorOf().find("poses.csv"), std::string::npos) << ErrorOf();
  SetUp();
  Write("scan2d.csv", "1796634000,5,laser\nnot-a-stamp,1,laser\n");
  EXPECT_NE(ErrorOf().find("scan2d.csv line 2"), std::string::npos) << ErrorOf();
}

TEST_F(MissionLogTest, FramesAreReadOnlyFromInsideTheLog) {
  std::filesystem::create_directories(dir_.path() / "lidar");
  Write("lidar/0001.pcd", "x");
  const MissionLog log = ReadMissionLog(dir_.path());
  EXPECT_EQ(FramePath(log, "lidar", "0001.pcd"), (dir_.path() / "lidar" / "0001.pcd").string());
  EXPECT_NO_THROW(FramePath(log, "lidar", "sub/not-yet-written.pcd"));
  std::filesystem::create_symlink("/etc/passwd", dir_.path() / "lidar" / "passwd.pcd");
  std::filesystem::create_symlink("0001.pcd", dir_.path() / "lidar" / "alias.pcd");
  EXPECT_NO_THROW(FramePath(log, "lidar", "alias.pcd"));  // a link that stays inside
  for (const std::string name :
       {"../poses.csv", "/etc/passwd", "a/../../mission.json", "passwd.pcd", "", "."}) {
    EXPECT_THROW(FramePath(log, "lidar", name), InvalidInput) << name;
  }
}

}  // namespace
}  // namespace cleanmap::missionlog

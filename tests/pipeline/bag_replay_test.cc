// ROS 1 bags through the one pipeline (pipeline::MissionReplayer, as `cleanmap replay FILE.bag`):
// the real leg_tracker bag through the laser path onto the legs its authors labelled, and one
// simulated mission recorded both as a mission log and as a bag giving the same store.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mapstore/map_store.h"
#include "missionlog/mission_log.h"
#include "pipeline/replay.h"
#include "recordings/bag_recording.h"
#include "recordings/mission_bag.h"
#include "server/cli.h"
#include "sim/mission_simulator.h"
#include "tests/testing/leg_tracker_csv.h"
#include "tests/testing/run_cli.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::recordings {
namespace {

using testing::CsvScan;
using testing::kLegBag;
using testing::LegTrackerOptions;
using testing::ReadLegCsv;

TEST(BagReplayTest, TheRealLegTrackerBagReplaysThroughTheLaserPathOntoItsLabelledLegs) {
  testing::TempDir dir("leg_bag");
  mapstore::MapStoreConfig config;
  config.path = dir.File("store.db");
  config.synchronous_full = false;
  mapstore::MapStore store(config);
  pipeline::MissionReplayer replayer(store, pipeline::PipelineConfig{});
  BagRecording bag(kLegBag, LegTrackerOptions());
  std::ostringstream progress;
  const pipeline::ReplayStats stats = replayer.Replay(bag, {}, progress, false);
  EXPECT_EQ(stats.laser_scans, 197);
  EXPECT_EQ(stats.skipped_frames, 0);
  const auto detections = store.ReadDetections("positive_1_extracted", "legs");
  ASSERT_GT(detections.size(), 50u);
  // The laser is the map here: the legs leg_tracker labelled in a scan are found as a person.
  const std::vector<CsvScan> csv = ReadLegCsv();
  int labelled = 0, found = 0;
  for (const CsvScan& scan : csv) {
    if (scan.legs.empty()) continue;
    ++labelled;
    bool hit = false;
    for (const maps::Detection& d : detections) {
      if (std::abs(d.t - scan.t) > 1e-6) continue;
      for (const auto& [x, y] : scan.legs) hit = hit || std::hypot(d.x - x, d.y - y) < 0.5;
    }
    found += hit;
  }
  std::printf("labelled scans %d, found %d, detections %zu\n", labelled, found, detections.size());
  EXPECT_GT(found, labelled * 8 / 10) << found << " of " << labelled;
}

// The simulated mission both ways: a short one with every sensor.
class MissionAsBagTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("mission_bag");
    sim::SimulationConfig sim;
    sim.mission_hours = {10.0};
    sim.mission_minutes = 0.75;
    sim.lidar_hz = 4;
    sim.azimuth_step_deg = 0.4;
    sim.floor_width = 320;
    sim.rgbd_hz = 2;
    sim.seed = 31;
    std::ostringstream progress;
    const auto summary = sim::Simulate(sim, dir_->File("logs"), progress);
    log_dir_ = summary.missions.at(0);
    MissionBagOptions bag;
    bag.compression = "lz4";
    WriteMissionBag(missionlog::ReadMissionLog(log_dir_), dir_->File("mission.bag"), bag);
  }
  static void TearDownTestSuite() { delete dir_; }

  static testing::TempDir* dir_;
  static std::filesystem::path log_dir_;
};

testing::TempDir* MissionAsBagTest::dir_ = nullptr;
std::filesystem::path MissionAsBagTest::log_dir_;

void ExpectSameDetections(mapstore::MapStore& a, mapstore::MapStore& b, const std::string& id,
                          const std::string& detector) {
  const auto x = a.ReadDetections(id, detector), y = b.ReadDetections(id, detector);
  ASSERT_EQ(x.size(), y.size()) << detector;
  EXPECT_GT(x.size(), 0u) << detector;
  for (size_t k = 0; k < x.size(); ++k) {
    EXPECT_EQ(x[k].t, y[k].t);
    // The bag's angles are float32 and its yaw a quaternion: equal to rounding.
    EXPECT_NEAR(x[k].x, y[k].x, 1e-5) << detector;
    EXPECT_NEAR(x[k].y, y[k].y, 1e-5) << detector;
  }
}

// Equal cell by cell within `cell_tolerance`, and equal in total: the bag's float32 scan angles and
// quaternion yaws move a track by ~1e-7 m, which can shift a sliver of a person's time across a
// cell edge (a few microseconds), but never adds or loses any.
void ExpectSameLayer(const maps::TiledLayer& a, const maps::TiledLayer& b, const std::string& what,
                     double cell_tolerance = 1e-9) {
  geometry::CellIndex a_min, a_max, b_min, b_max;
  ASSERT_EQ(a.TileBounds(&a_min, &a_max), b.TileBounds(&b_min, &b_max)) << what;
  if (a.empty()) return;
  ASSERT_EQ(a_min, b_min) << what;
  ASSERT_EQ(a_max, b_max) << what;
  int differ = 0, cells = 0;
  double sum_a = 0, sum_b = 0, worst = 0;
  for (int32_t j = a_min.j; j <= a_max.j; ++j) {
    for (int32_t i = a_min.i; i <= a_max.i; ++i) {
      const double x = a.Get({i, j}), y = b.Get({i, j});
      if (std::isnan(x) && std::isnan(y)) continue;
      cells += x != 0 || y != 0;
      sum_a += std::isnan(x) ? 0 : x;
      sum_b += std::isnan(y) ? 0 : y;
      differ += x != y;
      worst = std::max(worst, std::abs(x - y));
    }
  }
  std::printf("%s: %d of %d cells differ (at most %.3g), totals %.9g and %.9g\n", what.c_str(),
              differ, cells, worst, sum_a, sum_b);
  EXPECT_LE(worst, cell_tolerance) << what;
  EXPECT_NEAR(sum_a, sum_b, 1e-9 * std::max(1.0, std::abs(sum_a))) << what;
}

TEST_F(MissionAsBagTest, TheBagAndTheMissionLogOfOneMissionGiveTheSameStore) {
  const missionlog::MissionLog log = missionlog::ReadMissionLog(log_dir_);
  mapstore::MapStoreConfig a_config, b_config;
  a_config.path = dir_->File("from_log.db");
  b_config.path = dir_->File("from_bag.db");
  a_config.synchronous_full = b_config.synchronous_full = false;
  mapstore::MapStore from_log(a_config), from_bag(b_config);
  pipeline::PipelineConfig config;
  config.learning.enabled = false;
  std::ostringstream progress;
  pipeline::MissionReplayer log_replayer(from_log, config), bag_replayer(from_bag, config);
  const auto a = log_replayer.Replay(log, {}, progress, false);
  BagRecording bag(dir_->File("mission.bag"), BagOptions{});
  const auto b = bag_replayer.Replay(bag, {}, progress, false);
  EXPECT_EQ(bag.info().mission_id, log.info.mission_id);
  EXPECT_EQ(a.lidar_frames, b.lidar_frames);
  EXPECT_EQ(a.laser_scans, b.laser_scans);
  EXPECT_EQ(a.floor_frames, b.floor_frames);
  EXPECT_EQ(a.rgbd_frames, b.rgbd_frames);
  EXPECT_GT(a.rgbd_frames, 0);
  EXPECT_EQ(b.skipped_frames, 0);
  const std::string& id = log.info.mission_id;
  const auto x = from_log.GetMissionSummary(id), y = from_bag.GetMissionSummary(id);
  EXPECT_EQ(x.pose_count, y.pose_count);
  EXPECT_EQ(x.detection_count, y.detection_count);
  EXPECT_EQ(x.track_count, y.track_count);
  EXPECT_EQ(x.track_point_count, y.track_point_count);
  EXPECT_EQ(x.dirt_observation_count, y.dirt_observation_count);
  EXPECT_EQ(x.floor_object_count, y.floor_object_count);
  EXPECT_EQ(x.mission.start_t, y.mission.start_t);
  EXPECT_EQ(x.mission.end_t, y.mission.end_t);
  for (const std::string detector : {"lidar", "legs", "upper_body"}) {
    ExpectSameDetections(from_log, from_bag, id, detector);
  }
  for (const auto layer : {maps::LayerName::kPasses, maps::LayerName::kPersonSeconds,
                           maps::LayerName::kObservedSeconds, maps::LayerName::kDirt,
                           maps::LayerName::kDirtObserved}) {
    ExpectSameLayer(
        from_log.QueryLayer(log.info.site.id, layer, mapstore::LayerSelector::Mission(id)),
        from_bag.QueryLayer(log.info.site.id, layer, mapstore::LayerSelector::Mission(id)),
        std::string(ToString(layer)), layer == maps::LayerName::kPersonSeconds ? 1e-4 : 1e-9);
  }
  const auto map_a = from_log.GetStaticMap(log.info.site.id);
  const auto map_b = from_bag.GetStaticMap(log.info.site.id);
  ASSERT_TRUE(map_a && map_b);
  EXPECT_EQ(map_a->cells, map_b->cells);
}

using nlohmann::json;

TEST(BagCliTest, BagInfoListsTopicsAndTheMappingItWouldUse) {
  testing::TempDir dir("bag_info");
  std::ofstream(dir.File("topics.json")) << R"({"laser": "/training_scan"})";
  const auto run = testing::RunCleanmap({"bag-info", kLegBag, "--topics", dir.File("topics.json")});
  ASSERT_EQ(run.rc, 0) << run.err;
  const json info = json::parse(run.out);
  bool scans = false;
  for (const json& t : info["topics"]) {
    if (t["topic"] == "/training_scan") {
      scans = t["type"] == "sensor_msgs/LaserScan" && t["count"] == 197;
    }
  }
  EXPECT_TRUE(scans) << run.out;
  EXPECT_EQ(info["mapping"]["laser"], "/training_scan");
  EXPECT_TRUE(info["mapping"]["lidar"].is_null());
  EXPECT_EQ(info["frames"]["laser"], 197);
  EXPECT_EQ(info["poses"]["source"], "none: the robot stands at the map origin");
  EXPECT_EQ(info["mounts"]["laser"], "the configuration");
  // Without the topics file the bag has no topic cleanmap reads: bag-info says so, and still
  // lists the topics, so the user can write the file.
  const auto bare = testing::RunCleanmap({"bag-info", kLegBag});
  ASSERT_EQ(bare.rc, 0) << bare.err;
  const json described = json::parse(bare.out);
  EXPECT_TRUE(described["mapping"]["laser"].is_null());
  EXPECT_NE(described["problem"].get<std::string>().find("none of the sensor topics"),
            std::string::npos);
  EXPECT_EQ(described["topics"].size(), 3u);
  const auto refused = testing::RunCleanmap({"replay", kLegBag, "--db", dir.File("x.db")});
  EXPECT_EQ(refused.rc, 2);
  EXPECT_NE(refused.err.find("none of the sensor topics"), std::string::npos) << refused.err;
}

TEST(BagCliTest, ACorruptBagIsRefusedAndNothingIsStored) {
  testing::TempDir dir("bag_corrupt");
  std::ifstream in(kLegBag, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::ofstream(dir.File("cut.bag"), std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
  std::ofstream(dir.File("topics.json")) << R"({"laser": "/training_scan"})";
  const std::string db = dir.File("store.db");
  const auto run = testing::RunCleanmap(
      {"replay", dir.File("cut.bag"), "--db", db, "--topics", dir.File("topics.json")});
  EXPECT_EQ(run.rc, 2);
  EXPECT_NE(run.err.find("cut.bag"), std::string::npos) << run.err;
  mapstore::MapStoreConfig config;
  config.path = db;
  mapstore::MapStore store(config);
  EXPECT_TRUE(store.ListSites().empty());
}

TEST(BagCliTest, SimWritesEachMissionAsABagBesideItsLog) {
  testing::TempDir dir("sim_bag");
  const auto run = testing::RunCleanmap(
      {"sim", "--out", dir.File("logs"), "--mission-hours", "9", "--mission-minutes", "0.1",
       "--lidar-hz", "2", "--azimuth-step", "1", "--floor-width", "160", "--bag", "bz2"});
  ASSERT_EQ(run.rc, 0) << run.err;
  std::vector<std::filesystem::path> bags;
  for (const auto& e : std::filesystem::directory_iterator(dir.File("logs"))) {
    if (e.path().extension() == ".bag") bags.push_back(e.path());
  }
  ASSERT_EQ(bags.size(), 1u);
  const auto info = testing::RunCleanmap({"bag-info", bags[0].string()});
  ASSERT_EQ(info.rc, 0) << info.err;
  const json j = json::parse(info.out);
  EXPECT_TRUE(j["mission_record"]);
  EXPECT_EQ(j["mission"], bags[0].stem().string());
  EXPECT_EQ(j["mapping"]["lidar"], "/scan_float_intensity");
  EXPECT_EQ(j["mapping"]["map_frame"], "world");
  EXPECT_EQ(j["mapping"]["base_frame"], "vehicle");
  EXPECT_EQ(j["poses"]["source"], "tf world -> vehicle");
  EXPECT_EQ(j["mounts"]["floor_camera"], "tf vehicle -> floor_camera_optical_frame");
  EXPECT_GT(j["frames"]["lidar"].get<int>(), 5);
  const auto bad = testing::RunCleanmap(
      {"sim", "--out", dir.File("more"), "--mission-minutes", "0.1", "--bag", "gzip"});
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find("none, bz2 or lz4"), std::string::npos) << bad.err;
}

// A recording that cannot be read past its third frame, as a bag whose chunk goes bad mid-replay.
class FailingRecording : public missionlog::Recording {
 public:
  FailingRecording() {
    info_.site.id = "lab";
    info_.mission_id = "cut-short";
    info_.start_t = 1.7e9;
    info_.end_t = 1.7e9 + 1;
    info_.laser_mount = geometry::Extrinsics{};
    poses_ = {{info_.start_t, 0, 0, 0}, {info_.end_t, 0, 0, 0}};
  }
  const missionlog::MissionLogInfo& info() const override { return info_; }
  const std::vector<maps::Pose>& poses() const override { return poses_; }
  std::vector<missionlog::RecordedFrame> Frames() const override {
    std::vector<missionlog::RecordedFrame> frames;
    for (size_t k = 0; k < 10; ++k) {
      frames.push_back(
          {info_.start_t + 0.1 * static_cast<double>(k), missionlog::Sensor::kLaser, k});
    }
    return frames;
  }
  perception::LaserScan ReadScan(size_t index) override {
    if (index == 3) throw UnreadableRecording("cut-short.bag: corrupt bag: a chunk");
    perception::LaserScan scan;
    scan.angle_min = -1;
    scan.angle_increment = 0.01;
    scan.range_max = 10;
    scan.ranges.assign(200, 3.0f);
    return scan;
  }
  perception::LidarCloud ReadLidar(size_t) override { return {}; }
  missionlog::RecordedRgbdImages ReadRgbd(size_t) override { return {}; }
  missionlog::RecordedFloorImages ReadFloor(size_t, bool) override { return {}; }
  std::string Name() const override { return "cut-short.bag"; }

 private:
  missionlog::MissionLogInfo info_;
  std::vector<maps::Pose> poses_;
};

TEST(BagReplayTest, ARecordingThatBreaksMidReplayStoresNothingOfItsMission) {
  testing::TempDir dir("cut_short");
  mapstore::MapStoreConfig config;
  config.path = dir.File("store.db");
  mapstore::MapStore store(config);
  pipeline::MissionReplayer replayer(store, pipeline::PipelineConfig{});
  FailingRecording recording;
  std::ostringstream progress;
  EXPECT_THROW(replayer.Replay(recording, {}, progress, false), UnreadableRecording);
  EXPECT_FALSE(store.FindMission("cut-short"));
  EXPECT_TRUE(store.ReadDetections("cut-short", "legs").empty());
}

constexpr const char* kCapture = "../shared/data/velodyne/velodyne_vlp16.pcap";
constexpr const char* kCalibration = "../shared/data/velodyne/vlp16_calibration.yaml";

TEST(PcapCliTest, PcapInfoCountsTheRealCapturesRevolutionsPointsAndRings) {
  const auto run = testing::RunCleanmap(
      {"pcap-info", kCapture, "--calibration", kCalibration, "--cut-azimuth", "270"});
  ASSERT_EQ(run.rc, 0) << run.err;
  const json info = json::parse(run.out);
  EXPECT_EQ(info["data_packets"], 84);
  EXPECT_EQ(info["other_packets"], 16);
  // About 1.1 turns cut at 270 degrees: a sliver, one whole revolution, a sliver.
  ASSERT_EQ(info["revolutions"].size(), 3u);
  const json& whole = info["revolutions"][1];
  EXPECT_TRUE(whole["complete"]);
  EXPECT_GT(whole["points"].get<int>(), 15000);  // of 28,800 firings; the rest saw nothing
  EXPECT_NEAR(whole["seconds"].get<double>(), 0.1, 0.005);  // 10 Hz
  ASSERT_EQ(info["rings"].size(), 16u);
  for (const json& ring : info["rings"]) {
    const int id = ring["ring"];
    // The VLP-16's interleaved lasers: -15, +1, -13, +3, ... degrees.
    const double expected = id % 2 == 0 ? -15.0 + id : id;
    EXPECT_NEAR(ring["elevation_deg"].get<double>(), expected, 0.01) << "ring " << id;
  }
  EXPECT_GT(info["range_median_m"].get<double>(), 1.0);
  EXPECT_LT(info["range_median_m"].get<double>(), 50.0);
}

TEST(PcapCliTest, ReplayFeedsEachRevolutionAsALidarFrame) {
  testing::TempDir dir("pcap_replay");
  const std::string db = dir.File("store.db");
  const auto run = testing::RunCleanmap(
      {"replay", "--pcap", kCapture, "--calibration", kCalibration, "--db", db, "--site", "lab"});
  ASSERT_EQ(run.rc, 0) << run.err;
  const json stats = json::parse(run.out)["missions"][0];
  EXPECT_EQ(stats["mission"], "velodyne_vlp16");
  EXPECT_EQ(stats["lidar_frames"], 2);  // cut at 0 degrees: two partial turns
  EXPECT_EQ(stats["skipped_frames"], 0);
  mapstore::MapStoreConfig config;
  config.path = db;
  mapstore::MapStore store(config);
  const auto summary = store.GetMissionSummary("velodyne_vlp16");
  EXPECT_TRUE(summary.mission.ended);
  EXPECT_EQ(summary.mission.site_id, "lab");
  // The capture's returns went into the site's static map.
  const auto map = store.GetStaticMap("lab");
  ASSERT_TRUE(map);
  EXPECT_GT(std::count_if(map->cells.begin(), map->cells.end(), [](auto c) { return c == 100; }),
            50);
}

}  // namespace
}  // namespace cleanmap::recordings

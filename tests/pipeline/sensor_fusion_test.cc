// One person walking across in front of the robot, seen by the 3D lidar, the 2D laser and the
// forward RGB-D camera, each rendered by the simulator and perceived through the one pipeline's
// Perceive* stages: tracked from all three, they are one track whose position is surer than any
// one sensor makes it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "mapstore/map_store.h"
#include "missionlog/mission_log.h"
#include "pipeline/frame_ingest.h"
#include "pipeline/mission_writer.h"
#include "pipeline/replay.h"
#include "sim/forward_camera.h"
#include "sim/laser_sim.h"
#include "sim/lidar_sim.h"
#include "sim/mission_simulator.h"
#include "sim/ray_cast.h"
#include "sim/rgbd_eval.h"
#include "tests/testing/scratch_store.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

using Detections = std::map<std::string, std::vector<maps::Detection>>;

constexpr double kSeconds = 6.0;

// Across the robot's view 4.5 m ahead, at 0.4 m/s, legs swinging.
sim::World WorldAt(double t) {
  sim::World world;
  world.boxes.push_back({{9.0, -10, 0}, {9.4, 10, 3}, 80.0f, true});
  sim::BodyPose pose;
  pose.heading = M_PI / 2;
  pose.swing = 0.25 * std::sin(2 * M_PI * t);
  pose.stance = 0.2;
  world.people.push_back(sim::PersonWithBody(1, 4.5, -1.2 + 0.4 * t, 0.21, 1.75, pose));
  world.people.back().legs_reflectivity = 30;
  world.people.back().torso_reflectivity = 60;
  return world;
}

void Append(Detections& all, const std::string& detector,
            const std::vector<maps::Detection>& found) {
  auto& list = all[detector];
  list.insert(list.end(), found.begin(), found.end());
}

// Every sensor at 10 Hz but the camera, at 5 Hz; the robot stands at the origin.
Detections Perceive(pipeline::FrameIngest& ingest, const pipeline::PipelineConfig& c) {
  const geometry::Pose2D robot{0, 0, 0};
  Detections all;
  for (int k = 0; k < static_cast<int>(kSeconds * 10); ++k) {
    const double t = 0.1 * k;
    const sim::World world = WorldAt(t);
    const auto seed = static_cast<unsigned>(k + 1);
    auto cloud = sim::RenderVlp16(world, geometry::MapFromSensor(robot, c.lidar_mount), {}, seed);
    Append(all, "lidar", ingest.PerceiveLidar(t, robot, std::move(cloud), c.lidar_mount).people);
    const auto scan =
        sim::RenderScan2d(world, geometry::MapFromSensor(robot, c.laser_mount), {}, seed);
    Append(all, "legs", ingest.PerceiveScan(t, robot, scan, c.laser_mount).detections);
    if (k % 2 != 0) continue;
    const sim::ForwardFrame frame =
        sim::RenderForwardCamera(world, geometry::MapFromSensor(robot, c.rgbd_mount), {}, seed);
    const auto rgbd =
        ingest.PerceiveRgbd(t, robot, {frame.depth, frame.color, c.rgbd_intrinsics}, c.rgbd_mount);
    Append(all, "upper_body", rgbd.detections.upper_bodies);
    Append(all, "rgbd_legs", rgbd.detections.legs);
  }
  return all;
}

// The tracks of some detectors' detections, as the mission tracker would form them.
std::vector<perception::FinishedTrack> Track(const Detections& all,
                                             const std::vector<std::string>& detectors) {
  const perception::TrackerConfig config = pipeline::MissionTrackingConfig::DefaultTrackerConfig();
  std::vector<perception::DetectionFrame> frames;
  for (const auto& model : config.detectors) {
    if (std::find(detectors.begin(), detectors.end(), model.name) == detectors.end()) continue;
    const auto found = all.find(model.name);
    if (found == all.end()) continue;
    for (auto& f : pipeline::FramesOf(model, found->second)) frames.push_back(std::move(f));
  }
  std::stable_sort(frames.begin(), frames.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
  perception::PeopleTracker tracker(config);
  for (const auto& f : frames) tracker.Process(f.detector, f.t, f.z, f.sensor_pose, f.tags);
  return tracker.TakeFinished(true);
}

// The mean of var(x) + var(y) over the track's updates in the last two seconds.
double SteadyVariance(const perception::FinishedTrack& track) {
  double sum = 0;
  int n = 0;
  for (const auto& p : track.points) {
    if (p.t < kSeconds - 2.0) continue;
    sum += p.variance;
    ++n;
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::infinity();
}

TEST(SensorFusionTest, OnePersonSeenByThreeSensorsIsOneSurerTrack) {
  testing::TempDir dir("fusion");
  const auto store_ptr = testing::ScratchStore(dir);
  mapstore::MapStore& store = *store_ptr;
  pipeline::StoreMissionWriter writer(store);
  pipeline::PipelineConfig config;
  config.laser_mount.translation = {0.45, 0.0, 0.15};  // the bumper, at leg height
  pipeline::FrameIngest ingest(store, writer, config);
  const Detections all = Perceive(ingest, config);
  for (const char* d : {"lidar", "legs", "upper_body", "rgbd_legs"}) {
    EXPECT_GE(all.count(d) ? all.at(d).size() : 0u, 10u) << d << " sees the walker";
  }

  double best_alone = std::numeric_limits<double>::infinity();
  for (const std::vector<std::string>& sensor :
       std::vector<std::vector<std::string>>{{"lidar"}, {"legs"}, {"upper_body", "rgbd_legs"}}) {
    const auto tracks = Track(all, sensor);
    ASSERT_EQ(tracks.size(), 1u) << sensor[0] << " alone";
    best_alone = std::min(best_alone, SteadyVariance(tracks[0]));
    std::printf("%-10s alone: %zu detections, steady var(x) + var(y) %.5f m^2\n", sensor[0].c_str(),
                all.at(sensor[0]).size(), SteadyVariance(tracks[0]));
  }
  const auto fused = Track(all, {"lidar", "legs", "upper_body", "rgbd_legs"});
  ASSERT_EQ(fused.size(), 1u) << "one person, one track";
  std::printf("all three: steady var(x) + var(y) %.5f m^2\n", SteadyVariance(fused[0]));
  EXPECT_LT(SteadyVariance(fused[0]), best_alone);
  // And it is where they are.
  const auto& last = fused[0].points.back();
  EXPECT_NEAR(last.x, 4.5, 0.25);
  EXPECT_NEAR(last.y, -1.2 + 0.4 * last.t, 0.25);
}

}  // namespace
}  // namespace cleanmap

namespace cleanmap {
namespace {

// The forward camera through the mission log: the simulator writes its depth frames (no colour),
// replay perceives them, and their people are stored as the mission's upper_body and rgbd_legs
// detections, with the other sensors off so nothing else finds them.
TEST(SensorFusionTest, ForwardCameraFramesAreRecordedAndReplayed) {
  testing::TempDir dir("rgbd_replay");
  sim::SimulationConfig sim;
  sim.mission_hours = {12.0};
  sim.mission_minutes = 1;
  sim.lidar_hz = 0;
  sim.scan2d_hz = 0;
  sim.floor_hz = 0;
  sim.rgbd_hz = 2;
  sim.seed = 41;
  std::ostringstream progress;
  const sim::SimulationSummary summary = sim::Simulate(sim, dir.File("logs"), progress);
  ASSERT_EQ(summary.missions.size(), 1u);
  EXPECT_EQ(summary.rgbd_frames, 120);
  for (const auto& entry : std::filesystem::directory_iterator(summary.missions[0] / "rgbd")) {
    EXPECT_NE(entry.path().extension(), ".jpg");
    EXPECT_EQ(entry.path().string().find("color"), std::string::npos) << "depth only";
  }
  const auto store_ptr = testing::ScratchStore(dir);
  mapstore::MapStore& store = *store_ptr;
  pipeline::MissionReplayer replayer(store, pipeline::PipelineConfig{});
  const auto log = missionlog::ReadMissionLog(summary.missions[0]);
  const pipeline::ReplayStats stats = replayer.Replay(log, {}, progress, false);
  EXPECT_EQ(stats.rgbd_frames, 120);
  EXPECT_EQ(stats.lidar_frames + stats.floor_frames + stats.laser_scans, 0);
  EXPECT_GT(stats.rgbd_detections, 20) << "a supermarket at noon has people in front";
  const auto upper_bodies = store.ReadDetections(log.info.mission_id, "upper_body");
  EXPECT_GT(upper_bodies.size(), 10u);
  for (const auto& d : upper_bodies) EXPECT_TRUE(d.has_sensor());  // the polar model's pose

  // Against the truth: the detections are on people, centred on them (not on the front of their
  // heads) and as spread as the tracker's noise model for them says.
  const auto perceive = [&](double t, const geometry::Pose2D& robot,
                            const perception::RgbdFrame& frame) {
    const auto found = replayer.ingest().PerceiveRgbd(t, robot, frame, *log.info.rgbd_mount);
    return Detections{{"upper_body", found.detections.upper_bodies},
                      {"rgbd_legs", found.detections.legs}};
  };
  const auto eval = sim::EvaluateRgbdDetectors(log, perceive, {});
  const sim::RgbdDetectorEval& heads = eval.at("upper_body");
  std::printf(
      "upper_body: %d detections, precision %.2f, range error %+.3f m (std %.3f), bearing "
      "error std %.4f rad\n",
      heads.detections, heads.precision(), heads.range_bias(), heads.range_std(),
      heads.bearing_std());
  ASSERT_GE(heads.on_people, 10);
  EXPECT_GE(heads.precision(), 0.7);  // 0.93 over the training seeds' 1431
  EXPECT_LT(std::abs(heads.range_bias()), 0.05);
  // Training seeds' spreads: 0.044 m, 0.018 rad (the tracker's noise is wider,
  // mission_tracking.cc).
  EXPECT_LT(heads.range_std(), 0.08);
  EXPECT_LT(heads.bearing_std(), 0.04);
}

}  // namespace
}  // namespace cleanmap

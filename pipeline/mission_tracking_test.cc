#include "pipeline/mission_tracking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/errors.h"
#include "common/time_format.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::pipeline {
namespace {

struct Walker {
  Eigen::Vector2d start, velocity;
  Eigen::Vector2d At(double s) const { return start + s * velocity; }
};

class MissionTrackingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mapstore::MapStoreConfig config;
    config.path = dir_.File("m.db");
    store_ = std::make_unique<mapstore::MapStore>(config);
    writer_ = std::make_unique<StoreMissionWriter>(*store_);
    store_->CreateSite({"shop", "Shop", "UTC", 0.2, 60});
    store_->CreateMission({"m1", "shop", "r1", std::nullopt, std::nullopt, false});
  }

  // Lidar detections at 10 Hz and leg detections (range and bearing from a robot driving along
  // x) at 8 Hz of three walkers, as batches in a shuffled arrival order.
  std::vector<std::pair<std::string, std::vector<maps::Detection>>> Batches(double seconds) {
    std::mt19937 rng(5);
    std::normal_distribution<double> n(0.0, 0.05);
    std::vector<std::pair<std::string, std::vector<maps::Detection>>> batches;
    for (int k = 0; k < seconds * 10; ++k) {
      const double s = 0.1 * k;
      std::vector<maps::Detection> frame;
      for (const Walker& w : walkers_) {
        const Eigen::Vector2d p = w.At(s);
        frame.push_back({t0_ + s, p.x() + n(rng), p.y() + n(rng), 1.0, 0.9});
      }
      batches.emplace_back("lidar", frame);
    }
    for (int k = 0; k < seconds * 8; ++k) {
      const double s = 0.125 * k + 0.01;
      const Eigen::Vector3d robot(0.3 * s, -1.0, 0.1);
      std::vector<maps::Detection> frame;
      for (const Walker& w : walkers_) {
        const Eigen::Vector2d p = w.At(s);
        maps::Detection d{t0_ + s, p.x() + n(rng), p.y() + n(rng), 0.0, 1.0};
        d.sensor_x = robot.x(), d.sensor_y = robot.y(), d.sensor_yaw = robot.z();
        frame.push_back(d);
      }
      batches.emplace_back("legs", frame);
    }
    // Arrival order: by time, each batch delayed by up to 0.3 s.
    std::uniform_real_distribution<double> delay(0.0, 0.3);
    std::vector<std::pair<double, size_t>> order;
    for (size_t b = 0; b < batches.size(); ++b) {
      order.emplace_back(batches[b].second[0].t + delay(rng), b);
    }
    std::sort(order.begin(), order.end());
    std::vector<std::pair<std::string, std::vector<maps::Detection>>> arrived;
    for (const auto& [at, b] : order) arrived.push_back(batches[b]);
    return arrived;
  }

  void Ingest(MissionTracking& tracking, double seconds) {
    for (const auto& [detector, detections] : Batches(seconds)) {
      tracking.Validate(detector, detections);
      store_->AddDetections("m1", detector, detections);
      tracking.OnDetections("m1", detector, detections);
    }
  }

  testing::TempDir dir_{"mission_tracking"};
  std::unique_ptr<mapstore::MapStore> store_;
  std::unique_ptr<StoreMissionWriter> writer_;
  const double t0_ = ParseRfc3339("2026-12-01T10:00:00Z").value();
  const std::vector<Walker> walkers_ = {
      {{0, 0}, {0.8, 0.3}}, {{10, 5}, {-0.6, 0.0}}, {{2, 8}, {0.2, -0.7}}};
};

TEST_F(MissionTrackingTest, LiveTracksFollowThePeopleFromTwoDetectorsOutOfOrder) {
  MissionTracking tracking(*writer_, {});
  Ingest(tracking, 10.0);
  const LiveTracksView live = tracking.Live("m1");
  ASSERT_EQ(live.tracks.size(), 3u);
  // The newest frames wait in the reorder buffer; the tracker's clock is just behind them.
  EXPECT_GT(live.waiting_frames, 0u);
  EXPECT_NEAR(live.time, t0_ + 9.9 - 0.5, 0.2);
  for (const auto& track : live.tracks) {
    const double s = live.time - t0_;
    double nearest = 1e9;
    for (const Walker& w : walkers_) {
      nearest =
          std::min(nearest, (w.At(s) - Eigen::Vector2d(track.state(0), track.state(2))).norm());
    }
    EXPECT_LT(nearest, 0.3);
    EXPECT_GT(track.covariance(0, 0), 0.0);
  }
}

TEST_F(MissionTrackingTest, TrajectoriesComeFromTheStoreAndSurviveARestart) {
  std::vector<maps::Track> first;
  {
    MissionTracking tracking(*writer_, {});
    Ingest(tracking, 10.0);
    first = tracking.Trajectories("m1");
  }
  ASSERT_EQ(first.size(), 3u);
  for (const auto& track : first) {
    EXPECT_GT(track.points.size(), 120u);  // 10 Hz lidar and 8 Hz legs over ~10 s
    // Each trajectory follows one walker from start to end.
    const auto& a = track.points.front();
    const auto& b = track.points.back();
    int matches = 0;
    for (const Walker& w : walkers_) {
      matches += (w.At(a.t - t0_) - Eigen::Vector2d(a.x, a.y)).norm() < 0.4 &&
                 (w.At(b.t - t0_) - Eigen::Vector2d(b.x, b.y)).norm() < 0.4;
    }
    EXPECT_EQ(matches, 1) << track.id;
  }
  // A new process: the live tracker is rebuilt from the stored detections, and the kept
  // trajectories are the same.
  MissionTracking restarted(*writer_, {});
  EXPECT_EQ(restarted.Live("m1").tracks.size(), 3u);
  const auto again = restarted.Trajectories("m1");
  ASSERT_EQ(again.size(), first.size());
  for (size_t k = 0; k < again.size(); ++k) {
    EXPECT_EQ(again[k].id, first[k].id);
    EXPECT_EQ(again[k].points.size(), first[k].points.size());
  }
}

TEST_F(MissionTrackingTest, DetectionsAreCheckedAgainstTheConfiguredDetectors) {
  MissionTracking tracking(*writer_, {});
  const std::vector<maps::Detection> plain = {{t0_, 1, 1, 0, 1}};
  EXPECT_NO_THROW(tracking.Validate("lidar", plain));
  try {
    tracking.Validate("lidr", plain);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("lidar, legs, upper_body"), std::string::npos);
  }
  EXPECT_THROW(tracking.Validate("legs", plain), InvalidInput);  // needs the sensor pose
}

TEST(FramesOfTest, RangeAndBearingFromTheStoredSensorPose) {
  perception::DetectorModel legs{"legs", perception::ObservationModel::kPolar};
  maps::Detection d{100.0, 3.0, 4.0, 0, 1};
  d.sensor_x = 1.0, d.sensor_y = 2.0, d.sensor_yaw = M_PI / 2;
  maps::Detection same_frame = d;
  same_frame.x = 1.0, same_frame.y = 0.0;
  const auto frames = FramesOf(legs, std::vector<maps::Detection>{d, same_frame});
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_EQ(frames[0].z.size(), 2u);
  EXPECT_NEAR(frames[0].z[0](0), std::hypot(2.0, 2.0), 1e-12);
  EXPECT_NEAR(frames[0].z[0](1), -M_PI / 4, 1e-12);  // 45 degrees right of the sensor's heading
  EXPECT_NEAR(frames[0].z[1](0), 2.0, 1e-12);
  EXPECT_NEAR(std::abs(frames[0].z[1](1)), M_PI, 1e-12);  // straight behind
  EXPECT_EQ(frames[0].sensor_pose, Eigen::Vector3d(1.0, 2.0, M_PI / 2));
  perception::ObservationModel cartesian = perception::ObservationModel::kCartesian;
  perception::DetectorModel lidar{"lidar", cartesian};
  const auto positions = FramesOf(lidar, std::vector<maps::Detection>{d, same_frame});
  ASSERT_EQ(positions.size(), 1u);
  EXPECT_EQ(positions[0].z[0], Eigen::Vector2d(3.0, 4.0));
}

TEST(MissionTrackingConfigTest, IsValidated) {
  MissionTrackingConfig c;
  EXPECT_NO_THROW(ValidateMissionTrackingConfig(c));
  c.tracker.detectors.push_back(c.tracker.detectors[0]);
  EXPECT_THROW(ValidateMissionTrackingConfig(c), InvalidInput);
  c = {};
  c.tracker.std_limit = 0;
  EXPECT_THROW(ValidateMissionTrackingConfig(c), InvalidInput);
  c = {};
  c.reorder.window_s = -1;
  EXPECT_THROW(ValidateMissionTrackingConfig(c), InvalidInput);
  c = {};
  c.structure.radius_m = -0.1;
  EXPECT_THROW(ValidateMissionTrackingConfig(c), InvalidInput);
}

// A shelf end's face at x = 6, y in [1, 5], mapped as structure columns (0.1 m).
maps::StructureGrid ShelfFace() {
  std::vector<uint8_t> columns(10 * 60, 0);
  for (int j = 10; j < 50; ++j) columns[static_cast<size_t>(j * 10 + 6)] = 1;
  return maps::StructureGrid(0.1, 54, 0, 10, 60, std::move(columns));
}

// 15 s of lidar at 10 Hz: the face as a cluster's centroid on it, and a shopper walking along
// the face a body's half width in front of it.
std::vector<maps::Detection> FaceAndShopper(double t0) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.03);
  std::vector<maps::Detection> lidar;
  for (int k = 0; k < 150; ++k) {
    const double t = t0 + 0.1 * k;
    lidar.push_back({t, 6.0 + noise(rng), 2.4 + noise(rng), 1.0, 0.9});
    lidar.push_back({t, 5.77 + noise(rng), 1.2 + 0.2 * (t - t0) + noise(rng), 1.0, 0.9});
  }
  return lidar;
}

TEST_F(MissionTrackingTest, LiveTracksLeaveOutTheShelfFaceAsTheStoredOnesDo) {
  MissionTracking tracking(*writer_, {});
  std::vector<std::string> asked;
  tracking.SetStructureSource([&asked](const std::string& mission) {
    asked.push_back(mission);
    return ShelfFace();
  });
  const std::vector<maps::Detection> lidar = FaceAndShopper(t0_);
  for (size_t k = 0; k < lidar.size(); k += 2) {  // one frame (face and shopper) at a time
    const std::vector<maps::Detection> frame(lidar.begin() + static_cast<long>(k),
                                             lidar.begin() + static_cast<long>(k) + 2);
    store_->AddDetections("m1", "lidar", frame);
    tracking.OnDetections("m1", "lidar", frame);
  }
  const LiveTracksView live = tracking.Live("m1");
  ASSERT_EQ(live.tracks.size(), 1u);
  EXPECT_NEAR(live.tracks[0].state(0), 5.77, 0.15);  // the shopper, not the face at x = 6
  EXPECT_EQ(asked, std::vector<std::string>{"m1"});  // once, when the live tracker was made
  // Without the source, the face is followed too.
  MissionTracking unfiltered(*writer_, {});
  EXPECT_EQ(unfiltered.Live("m1").tracks.size(), 2u);
}

TEST(TrackDetectionsTest, APersonOnAShelfFaceIsNotAPersonButAShopperBesideItIs) {
  const maps::StructureGrid shelf = ShelfFace();
  const std::map<std::string, std::vector<maps::Detection>> detections = {
      {"lidar", FaceAndShopper(100.0)}};
  MissionTrackingConfig config;
  EXPECT_EQ(TrackDetections(config, detections).size(), 2u);
  const auto tracks = TrackDetections(config, detections, &shelf);
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_GT(tracks[0].points.size(), 100u);
  EXPECT_NEAR(tracks[0].points.back().y, 1.2 + 0.2 * 14.9, 0.3);
  config.structure.enabled = false;
  EXPECT_EQ(TrackDetections(config, detections, &shelf).size(), 2u);
}

}  // namespace
}  // namespace cleanmap::pipeline

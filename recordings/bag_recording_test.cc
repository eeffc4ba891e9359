// ROS 1 bags: the real leg_tracker bag against the CSV of the same scans, bags this test writes
// with librosbag's writer for every message layout the reader takes (and bz2 and lz4 chunks),
// the tf tree's interpolation, and bags that cannot be read. Replaying bags through the pipeline
// is tests/pipeline/bag_replay_test.cc.
#include "recordings/bag_recording.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "geometry/frames.h"
#include "perception/floor/image_io.h"
#include "recordings/ros_bag_writer.h"
#include "tests/testing/leg_tracker_csv.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::recordings {
namespace {

using testing::CsvScan;
using testing::kLegBag;
using testing::LegTrackerOptions;
using testing::ReadLegCsv;

TEST(BagRecordingTest, TheRealLegTrackerBagsScansEqualTheCsvOfTheSameScans) {
  BagRecording bag(kLegBag, LegTrackerOptions());
  const std::vector<CsvScan> csv = ReadLegCsv();
  const auto frames = bag.Frames();
  ASSERT_EQ(frames.size(), 197u);
  ASSERT_EQ(csv.size(), frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    const perception::LaserScan scan = bag.ReadScan(frames[k].index);
    EXPECT_NEAR(scan.t, csv[k].t, 1e-6);
    EXPECT_NEAR(scan.angle_min, csv[k].angle_min, 1e-6);
    EXPECT_NEAR(scan.angle_increment, csv[k].angle_increment, 1e-9);
    ASSERT_EQ(scan.ranges.size(), csv[k].ranges.size());
    for (size_t b = 0; b < scan.ranges.size(); ++b) {
      const double expected = std::stod(csv[k].ranges[b]);
      if (std::isfinite(expected)) {
        ASSERT_NEAR(scan.ranges[b], expected, 5.1e-5) << "scan " << k << " beam " << b;
      } else {
        ASSERT_EQ(std::isnan(scan.ranges[b]), std::isnan(expected));
      }
    }
  }
  // No tf and no odometry: a fixed laser, the robot at the origin.
  EXPECT_EQ(bag.poses().size(), 2u);
  EXPECT_EQ(bag.poses().front().x, 0.0);
  EXPECT_TRUE(bag.info().laser_mount.has_value());
  EXPECT_EQ(bag.info().mission_id, "positive_1_extracted");
}

RosTransform Yawed(double x, double y, double z, double yaw) {
  return {x, y, z, 0, 0, std::sin(yaw / 2), std::cos(yaw / 2)};
}

perception::LidarCloud SomePoints() {
  perception::LidarCloud cloud;
  for (int k = 0; k < 50; ++k) {
    cloud.push_back({0.1f * static_cast<float>(k), -0.05f * static_cast<float>(k),
                     0.3f + 0.01f * static_cast<float>(k), static_cast<float>(k % 7)});
  }
  return cloud;
}

perception::DepthImage SomeDepth() {
  perception::DepthImage depth(32, 24);
  for (size_t k = 0; k < depth.data.size(); ++k) {
    depth.data[k] = k % 11 == 0 ? 0 : static_cast<uint16_t>(800 + k);
  }
  return depth;
}

perception::ColorImage SomeColor() {
  perception::ColorImage color(32, 24);
  for (size_t k = 0; k < color.data.size(); ++k) color.data[k] = static_cast<uint8_t>(k * 7);
  return color;
}

// A robot's bag without cleanmap's record: a float64 cloud without intensity on the FLOBOT topic,
// padded; bgr8 and 32FC1 forward-camera images; rgb8 or PNG colour and compressedDepth floor
// images;
// poses from odometry only; the mounts on /tf_static, cameras in optical frames.
void WriteRobotBag(const std::string& path, BagCompression compression) {
  RosBagWriter bag(path, compression);
  const double t0 = 1.7e9;
  bag.Transforms("/tf_static", t0,
                 {{"base_link", "velodyne", Yawed(0.1, 0, 0.9, 0.2)},
                  {"base_link", "laser", Yawed(0.3, 0, 0.15, 0)}});
  // An optical frame: z forward, x right, y down, looking along the robot's x.
  bag.Transforms("/tf_static", t0,
                 {{"base_link", "cam_optical", {0.35, 0, 0.55, -0.5, 0.5, -0.5, 0.5}}});
  bag.CameraInfo("/camera_2/depth/camera_info", t0, "cam_optical", {100, 101, 15.5, 11.5}, 32, 24);
  for (int k = 0; k < 5; ++k) {
    const double t = t0 + 0.1 * k;
    bag.Odometry("/odom", t, "odom", "base_link", 1.0 + k, 2.0, 0.1 * k);
    bag.Cloud("/scan_float_intensity", t, "velodyne", SomePoints(), {false, true, 4});
    perception::LaserScan scan;
    scan.angle_min = -1.5;
    scan.angle_increment = 0.01;
    scan.range_min = 0.1;
    scan.range_max = 10;
    scan.ranges.assign(300, 2.5f);
    scan.ranges[7] = INFINITY;
    bag.Scan("/scan", t, "laser", scan);
    bag.Depth("/camera_2/depth/image", t + 0.01, "cam_optical", SomeDepth(), true);
    bag.Color("/camera_2/rgb/image_rect_color", t + 0.012, "cam_optical", SomeColor(), true);
    if (compression == BagCompression::kNone) {  // raw rgb8 here, PNG in the compressed bags
      bag.Color("/floor_camera/rgb/image_raw", t, "floor", SomeColor(), false);
    } else {
      bag.Compressed("/floor_camera/rgb/image_raw/compressed", t, "floor", "png",
                     perception::EncodePng(SomeColor()));
    }
    bag.Compressed("/floor_camera/depth/image_raw/compressedDepth", t + 0.001, "floor",
                   "16UC1; compressedDepth",
                   std::string(12, '\0') + perception::EncodePng(SomeDepth()));
  }
}

class RobotBagTest : public ::testing::TestWithParam<BagCompression> {};

TEST_P(RobotBagTest, EveryMessageLayoutReadsBackAsWritten) {
  testing::TempDir dir("robot_bag");
  const std::string path = dir.File("robot.bag");
  WriteRobotBag(path, GetParam());
  BagOptions options;
  options.site_id = "shop";
  BagRecording bag(path, options);
  EXPECT_EQ(bag.info().site.id, "shop");
  EXPECT_EQ(bag.info().mission_id, "robot");
  size_t lidar = 0, laser = 0, floor = 0, rgbd = 0;
  for (const auto& f : bag.Frames()) {
    lidar += f.sensor == missionlog::Sensor::kLidar;
    laser += f.sensor == missionlog::Sensor::kLaser;
    floor += f.sensor == missionlog::Sensor::kFloor;
    rgbd += f.sensor == missionlog::Sensor::kRgbd;
  }
  EXPECT_EQ(lidar, 5u);
  EXPECT_EQ(laser, 5u);
  EXPECT_EQ(floor, 5u);
  EXPECT_EQ(rgbd, 5u);
  const perception::LidarCloud cloud = bag.ReadLidar(3);
  const perception::LidarCloud expected = SomePoints();
  ASSERT_EQ(cloud.size(), expected.size());
  for (size_t k = 0; k < cloud.size(); ++k) {
    EXPECT_EQ(cloud[k].x, expected[k].x);
    EXPECT_EQ(cloud[k].z, expected[k].z);
    EXPECT_EQ(cloud[k].intensity, 0.0f);  // the layout has none
  }
  const perception::LaserScan scan = bag.ReadScan(2);
  EXPECT_EQ(scan.ranges.size(), 300u);
  EXPECT_TRUE(std::isinf(scan.ranges[7]));
  EXPECT_FLOAT_EQ(static_cast<float>(scan.angle_min), -1.5f);
  const auto rgbd_images = bag.ReadRgbd(1);
  EXPECT_EQ(rgbd_images.depth.data, SomeDepth().data);  // 32FC1 metres back to millimetres
  EXPECT_EQ(rgbd_images.color.data, SomeColor().data);  // bgr8 to rgb8
  const auto floor_images = bag.ReadFloor(4, true);
  EXPECT_EQ(floor_images.color.data, SomeColor().data);
  EXPECT_EQ(floor_images.depth.data, SomeDepth().data);
  EXPECT_EQ(floor_images.color_png, perception::EncodePng(SomeColor()));  // kept as recorded
  // Poses from odometry; mounts from the tf tree, the camera's optical frame turned to its body.
  ASSERT_EQ(bag.poses().size(), 5u);
  EXPECT_DOUBLE_EQ(bag.poses()[2].x, 3.0);
  EXPECT_NEAR(bag.poses()[2].yaw, 0.2, 1e-12);
  EXPECT_NEAR(bag.info().lidar_mount.yaw, 0.2, 1e-12);
  EXPECT_NEAR(bag.info().lidar_mount.translation.z(), 0.9, 1e-12);
  ASSERT_TRUE(bag.info().rgbd_mount.has_value());
  EXPECT_NEAR(bag.info().rgbd_mount->roll, 0, 1e-9);
  EXPECT_NEAR(bag.info().rgbd_mount->pitch, 0, 1e-9);
  EXPECT_NEAR(bag.info().rgbd_mount->yaw, 0, 1e-9);
  EXPECT_EQ(bag.info().rgbd_intrinsics.fy, 101);
  EXPECT_NE(bag.DescribeJson().find("\"odometry /odom\""), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Compression, RobotBagTest,
                         ::testing::Values(BagCompression::kNone, BagCompression::kBz2,
                                           BagCompression::kLz4));

TEST(BagRecordingTest, PosesComposeTheTfTreeInterpolatedInTime) {
  testing::TempDir dir("tf_bag");
  const std::string path = dir.File("tf.bag");
  {
    RosBagWriter bag(path, BagCompression::kNone);
    const double t0 = 1.7e9;
    // Localisation moves odom in the world at 0.5 Hz; odometry runs at 10 Hz.
    bag.Transforms("/tf", t0, {{"map", "odom", Yawed(0, 0, 0, 0)}});
    bag.Transforms("/tf", t0 + 2, {{"map", "odom", Yawed(1.0, 0, 0, 0)}});
    for (int k = 0; k <= 20; ++k) {
      bag.Transforms("/tf", t0 + 0.1 * k,
                     {{"odom", "base_link", Yawed(0.1 * k, 0.5, 0, M_PI / 2)}});
    }
    bag.Scan("/scan", t0 + 1, "base_link", [] {
      perception::LaserScan s;
      s.angle_increment = 0.1;
      s.range_max = 5;
      s.ranges.assign(10, 1.0f);
      return s;
    }());
  }
  BagRecording bag(path, BagOptions{});
  ASSERT_EQ(bag.poses().size(), 21u);
  // At t0 + 1 s odom is half way (0.5 m) along, the robot 1.0 m along odom.
  EXPECT_NEAR(bag.poses()[10].x, 1.5, 1e-9);
  EXPECT_NEAR(bag.poses()[10].y, 0.5, 1e-9);
  EXPECT_NEAR(bag.poses()[10].yaw, M_PI / 2, 1e-9);
  EXPECT_NE(bag.DescribeJson().find("\"tf map -> base_link\""), std::string::npos);
}

TEST(BagRecordingTest, PosesComeFromTheMovingLinkBelowAStaticBaseLink) {
  testing::TempDir dir("static_base");
  const std::string path = dir.File("tf.bag");
  {
    RosBagWriter bag(path, BagCompression::kLz4);
    const double t0 = 1.7e9;
    bag.Transforms("/tf_static", t0, {{"base_footprint", "base_link", Yawed(0, 0, 0.1, 0)}});
    for (int k = 0; k <= 10; ++k) {
      bag.Transforms("/tf", t0 + 0.1 * k, {{"map", "base_footprint", Yawed(0.2 * k, 0, 0, 0)}});
    }
    perception::LaserScan s;
    s.angle_increment = 0.1;
    s.range_max = 5;
    s.ranges.assign(10, 1.0f);
    bag.Scan("/scan", t0 + 0.5, "base_link", s);
  }
  BagRecording bag(path, BagOptions{});
  ASSERT_EQ(bag.poses().size(), 11u);
  EXPECT_NEAR(bag.poses()[5].x, 1.0, 1e-9);
  EXPECT_NE(bag.DescribeJson().find("\"tf map -> base_link\""), std::string::npos);
}

TEST(BagRecordingTest, AFloorCameraLookingStraightDownKeepsItsHeading) {
  testing::TempDir dir("down");
  const std::string path = dir.File("down.bag");
  geometry::Extrinsics down;
  down.translation = {0.4, -0.1, 0.5};
  down.pitch = M_PI / 2;
  down.yaw = 0.3;
  const Eigen::Isometry3d expected = geometry::RobotFromSensor(down);
  {
    RosBagWriter bag(path, BagCompression::kNone);
    const Eigen::Quaterniond q(expected.linear());
    bag.Transforms("/tf_static", 1.7e9,
                   {{"base_link", "floor", {0.4, -0.1, 0.5, q.x(), q.y(), q.z(), q.w()}}});
    // Colour at 10 Hz, depth at 5 Hz: each depth image makes one floor frame, not two.
    for (int k = 0; k < 10; ++k) {
      bag.Color("/floor_camera/rgb/image_raw", 1.7e9 + 0.1 * k, "floor", SomeColor(), false);
      if (k % 2 == 0)
        bag.Depth("/floor_camera/depth/image_raw", 1.7e9 + 0.1 * k + 0.004, "floor", SomeDepth(),
                  false);
    }
  }
  BagRecording bag(path, BagOptions{});
  EXPECT_EQ(bag.Frames().size(), 5u);
  const Eigen::Isometry3d got = geometry::RobotFromSensor(bag.info().floor_mount);
  EXPECT_TRUE(got.isApprox(expected, 1e-9)) << got.matrix() << "\n" << expected.matrix();
}

TEST(BagRecordingTest, ATopicOfTheWrongTypeIsNotASensor) {
  testing::TempDir dir("wrong_type");
  const std::string path = dir.File("wrong.bag");
  {
    RosBagWriter bag(path, BagCompression::kNone);
    bag.String("/scan", 1.7e9, "a laser this is not");
  }
  try {
    BagRecording bag(path, BagOptions{});
    ADD_FAILURE() << "a bag of no sensor was read";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("none of the sensor topics"), std::string::npos);
  }
  BagOptions describe;
  describe.require_sensor_topic = false;
  BagRecording bag(path, describe);
  EXPECT_NE(bag.DescribeJson().find("\"laser\": null"), std::string::npos) << bag.DescribeJson();
  EXPECT_NE(bag.DescribeJson().find("std_msgs/String"), std::string::npos);
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void Write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(BagRecordingTest, TruncatedUnindexedAndCorruptBagsSayWhatIsWrong) {
  testing::TempDir dir("bad_bags");
  const std::string real = Bytes(kLegBag);
  Write(dir.File("truncated.bag"), real.substr(0, real.size() / 2));
  std::string unindexed = real;
  const size_t at = unindexed.find("index_pos=");
  ASSERT_NE(at, std::string::npos);
  std::fill_n(unindexed.begin() + static_cast<long>(at + 10), 8, '\0');
  Write(dir.File("unindexed.bag"), unindexed);
  WriteRobotBag(dir.File("bz2.bag"), BagCompression::kBz2);
  std::string corrupt = Bytes(dir.File("bz2.bag"));
  const size_t chunk = corrupt.find("BZh");  // a bz2 stream's magic, at a chunk's data
  ASSERT_NE(chunk, std::string::npos);
  for (size_t k = chunk + 40; k < chunk + 240; ++k)
    corrupt[k] = static_cast<char>(corrupt[k] ^ 0x5a);
  Write(dir.File("corrupt.bag"), corrupt);
  WriteRobotBag(dir.File("lz4.bag"), BagCompression::kLz4);
  std::string corrupt_lz4 = Bytes(dir.File("lz4.bag"));
  const size_t lz4_chunk = corrupt_lz4.find("compression=lz4");
  ASSERT_NE(lz4_chunk, std::string::npos);
  for (size_t k = lz4_chunk + 200; k < lz4_chunk + 600; ++k) {
    corrupt_lz4[k] = static_cast<char>(corrupt_lz4[k] ^ 0x33);
  }
  Write(dir.File("corrupt_lz4.bag"), corrupt_lz4);
  Write(dir.File("text.bag"), "not a bag at all\n");

  auto error_of = [&](const std::string& name) -> std::string {
    try {
      BagRecording bag(dir.File(name), LegTrackerOptions());
    } catch (const UnreadableRecording& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error_of("truncated.bag").find("truncated.bag: "), std::string::npos);
  EXPECT_NE(error_of("unindexed.bag").find("no index"), std::string::npos);
  // Found by the whole-bag read on opening, not later.
  EXPECT_NE(error_of("corrupt.bag").find("corrupt.bag: corrupt bag: "), std::string::npos)
      << error_of("corrupt.bag");
  EXPECT_NE(error_of("corrupt_lz4.bag").find("corrupt"), std::string::npos)
      << error_of("corrupt_lz4.bag");
  EXPECT_NE(error_of("text.bag").find("not a readable ROS 1 bag"), std::string::npos);
  EXPECT_NE(error_of("missing.bag").find("no such bag file"), std::string::npos);
}

}  // namespace
}  // namespace cleanmap::recordings

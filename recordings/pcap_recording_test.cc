// The real VLP-16 capture as a recorded mission: one lidar frame per revolution, whatever order
// replay's workers ask for them in.
#include "recordings/pcap_recording.h"

#include <gtest/gtest.h>

namespace cleanmap::recordings {
namespace {

constexpr const char* kCapture = "../shared/data/velodyne/velodyne_vlp16.pcap";
constexpr const char* kCalibration = "../shared/data/velodyne/vlp16_calibration.yaml";

PcapOptions CutAt270() {
  PcapOptions options;
  options.calibration = ReadVelodyneCalibration(kCalibration);
  options.decoder.cut_azimuth_deg = 270;
  options.site_id = "yard";
  return options;
}

bool Same(const perception::LidarCloud& a, const perception::LidarCloud& b) {
  if (a.size() != b.size()) return false;
  for (size_t k = 0; k < a.size(); ++k) {
    if (a[k].x != b[k].x || a[k].y != b[k].y || a[k].z != b[k].z) return false;
  }
  return true;
}

TEST(PcapRecordingTest, EachRevolutionIsALidarFrameOfAStandingRobot) {
  PcapRecording capture(kCapture, CutAt270());
  const auto frames = capture.Frames();
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_LT(frames[0].t, frames[1].t);
  EXPECT_NEAR(frames[2].t - frames[0].t, 0.11, 0.01);  // the capture's 110 ms
  EXPECT_EQ(capture.info().mission_id, "velodyne_vlp16");
  EXPECT_EQ(capture.info().site.id, "yard");
  ASSERT_EQ(capture.poses().size(), 2u);
  EXPECT_EQ(capture.poses()[1].x, 0.0);
  EXPECT_EQ(capture.ReadLidar(1).size(), 17948u);  // the whole turn
}

TEST(PcapRecordingTest, FramesAskedForOutOfOrderOrTwiceAreTheSame) {
  PcapRecording in_order(kCapture, CutAt270()), shuffled(kCapture, CutAt270());
  std::vector<perception::LidarCloud> expected;
  for (size_t k = 0; k < 3; ++k) expected.push_back(in_order.ReadLidar(k));
  EXPECT_TRUE(Same(shuffled.ReadLidar(2), expected[2]));
  EXPECT_TRUE(Same(shuffled.ReadLidar(0), expected[0]));
  EXPECT_TRUE(Same(shuffled.ReadLidar(1), expected[1]));
  EXPECT_TRUE(Same(shuffled.ReadLidar(0), expected[0]));  // again: decoded from the start
  EXPECT_THROW(shuffled.ReadLidar(3), InvalidInput);
  EXPECT_THROW(shuffled.ReadScan(0), InvalidInput);
}

TEST(PcapRecordingTest, AFileThatIsNotACaptureIsRefused) {
  EXPECT_THROW(PcapRecording("../shared/data/velodyne/vlp16_calibration.yaml", PcapOptions{}),
               InvalidInput);
}

}  // namespace
}  // namespace cleanmap::recordings

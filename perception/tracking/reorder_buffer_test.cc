#include "perception/tracking/reorder_buffer.h"

#include <gtest/gtest.h>

#include <random>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

DetectionFrame Frame(const std::string& detector, double t, int n = 1) {
  DetectionFrame f{detector, t, {}, Eigen::Vector3d::Zero(), {}};
  for (int k = 0; k < n; ++k) f.z.emplace_back(t, k);
  return f;
}

TEST(ReorderBufferTest, ShuffledFramesLeaveInTimeOrder) {
  ReorderBuffer buffer({.window_s = 0.5, .max_frames = 1000});
  // 10 Hz from two detectors, each frame delayed by up to 0.4 s (less than the window).
  std::vector<std::pair<double, DetectionFrame>> arrivals;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> delay(0.0, 0.4);
  for (int k = 0; k < 200; ++k) {
    arrivals.emplace_back(0.1 * k + delay(rng), Frame("lidar", 0.1 * k));
    arrivals.emplace_back(0.1 * k + 0.05 + delay(rng), Frame("legs", 0.1 * k + 0.05));
  }
  std::sort(arrivals.begin(), arrivals.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<DetectionFrame> out;
  for (auto& [arrival, frame] : arrivals) {
    for (auto& f : buffer.Push(std::move(frame))) out.push_back(std::move(f));
  }
  for (auto& f : buffer.Flush()) out.push_back(std::move(f));
  ASSERT_EQ(out.size(), 400u);
  for (size_t k = 1; k < out.size(); ++k) EXPECT_LE(out[k - 1].t, out[k].t);
  EXPECT_EQ(buffer.late_frames(), 0);
  EXPECT_EQ(buffer.waiting(), 0u);
}

TEST(ReorderBufferTest, SameDetectorAndTimeMergeIntoOneFrame) {
  ReorderBuffer buffer({.window_s = 1.0, .max_frames = 10});
  DetectionFrame a = Frame("lidar", 5.0, 2);
  a.tags = {7, 8};
  EXPECT_TRUE(buffer.Push(std::move(a)).empty());
  EXPECT_TRUE(buffer.Push(Frame("lidar", 5.0, 3)).empty());  // no tags: -1 for these
  const auto out = buffer.Flush();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].z.size(), 5u);
  EXPECT_EQ(out[0].tags, (std::vector<int64_t>{7, 8, -1, -1, -1}));
}

TEST(ReorderBufferTest, TooLateFramesPassAtOnceAndAreCounted) {
  ReorderBuffer buffer({.window_s = 0.5, .max_frames = 100});
  buffer.Push(Frame("lidar", 10.0));
  const auto released = buffer.Push(Frame("lidar", 11.0));  // 10.0 leaves
  ASSERT_EQ(released.size(), 1u);
  const auto late = buffer.Push(Frame("lidar", 9.0));
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0].t, 9.0);
  EXPECT_EQ(buffer.late_frames(), 1);
}

TEST(ReorderBufferTest, BoundedWhenTimeStandsStill) {
  // A burst of frames at one detector-time pair per frame but no newer ones: the oldest leave
  // once max_frames wait, so memory stays bounded.
  ReorderBuffer buffer({.window_s = 1e6, .max_frames = 8});
  size_t released = 0;
  for (int k = 0; k < 100; ++k) released += buffer.Push(Frame("d" + std::to_string(k), 1.0)).size();
  EXPECT_EQ(buffer.waiting(), 8u);
  EXPECT_EQ(released, 92u);
}

TEST(ReorderBufferTest, RejectsBadInput) {
  EXPECT_THROW(ReorderBuffer({.window_s = -1, .max_frames = 1}), InvalidInput);
  EXPECT_THROW(ReorderBuffer({.window_s = 1, .max_frames = 0}), InvalidInput);
  ReorderBuffer buffer({});
  EXPECT_THROW(buffer.Push(Frame("lidar", std::nan(""))), InvalidInput);
  DetectionFrame f = Frame("lidar", 1.0, 2);
  f.tags = {1};
  EXPECT_THROW(buffer.Push(std::move(f)), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::perception

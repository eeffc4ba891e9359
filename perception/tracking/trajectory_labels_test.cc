#include "perception/tracking/trajectory_labels.h"

#include <gtest/gtest.h>

#include <random>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

// A trajectory at 10 Hz moving at `speed` along x, with position jitter and the filter's
// velocity estimate jittering too.
std::vector<TrackPointEstimate> Trajectory(double speed, double seconds, double jitter,
                                           double variance, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, jitter);
  std::vector<TrackPointEstimate> points;
  for (int k = 0; k <= static_cast<int>(seconds * 10); ++k) {
    const double t = 0.1 * k;
    points.push_back({t, speed * t + n(rng), n(rng), speed + n(rng), n(rng), variance, k});
  }
  return points;
}

TEST(TrajectoryLabelsTest, WalkerIsHuman) {
  const TrajectoryLabelConfig c;
  EXPECT_EQ(LabelTrajectory(Trajectory(0.7, 8, 0.03, 0.01), c), TrajectoryLabel::kHuman);
  // 2.8 m at 0.7 m/s is not yet far enough.
  EXPECT_EQ(LabelTrajectory(Trajectory(0.7, 4, 0.0, 0.01), c), TrajectoryLabel::kUnknown);
}

TEST(TrajectoryLabelsTest, RunnerAndCrawlerAreNotLabelled) {
  const TrajectoryLabelConfig c;
  EXPECT_EQ(LabelTrajectory(Trajectory(2.0, 5, 0.02, 0.01), c), TrajectoryLabel::kUnknown);
  EXPECT_EQ(LabelTrajectory(Trajectory(0.15, 30, 0.0, 0.01), c), TrajectoryLabel::kUnknown);
}

TEST(TrajectoryLabelsTest, JitteringStandingObjectIsStatic) {
  const TrajectoryLabelConfig c;
  // 2 cm of jitter at 10 Hz for 10 s sums to about 2.5 m of raw steps; averaged per second it is
  // a few centimetres.
  const auto still = Trajectory(0.0, 10, 0.02, 0.005);
  double raw = 0;
  for (size_t k = 1; k < still.size(); ++k) {
    raw += std::hypot(still[k].x - still[k - 1].x, still[k].y - still[k - 1].y);
  }
  EXPECT_GT(raw, 1.0);
  EXPECT_LT(MeasureMotion(still, c.path_step_s).path, 0.2);
  EXPECT_EQ(LabelTrajectory(still, c), TrajectoryLabel::kStatic);
  // An unsure filter (variance above the limit) says nothing.
  EXPECT_EQ(LabelTrajectory(Trajectory(0.0, 10, 0.02, 0.05), c), TrajectoryLabel::kUnknown);
}

TEST(TrajectoryLabelsTest, MotionFigures) {
  const auto walk = Trajectory(0.5, 10, 0.0, 0.01);
  const TrajectoryMotion m = MeasureMotion(walk, 1.0);
  EXPECT_DOUBLE_EQ(m.duration, 10.0);
  EXPECT_NEAR(m.mean_speed, 0.5, 1e-12);
  EXPECT_NEAR(m.mean_variance, 0.01, 1e-12);
  // Averages of 1 s steps: from the mean of [0, 0.9] s to the mean of the last step.
  EXPECT_NEAR(m.path, 0.5 * (10.0 - 0.45), 1e-9);
  EXPECT_EQ(LabelTrajectory({}, {}), TrajectoryLabel::kUnknown);
}

TEST(TrajectoryLabelsTest, ConfigIsValidated) {
  TrajectoryLabelConfig c;
  EXPECT_NO_THROW(ValidateTrajectoryLabelConfig(c));
  c.human_min_speed = 2.0;
  EXPECT_THROW(ValidateTrajectoryLabelConfig(c), InvalidInput);
  c = {};
  c.static_max_variance = -1;
  EXPECT_THROW(ValidateTrajectoryLabelConfig(c), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::perception

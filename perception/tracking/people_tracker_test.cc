#include "perception/tracking/people_tracker.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <set>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

// Runs people along straight paths at 10 Hz and returns the finished tracks.
struct Walker {
  Eigen::Vector2d start, velocity;
  double from = 0, to = 1e9;  // seen in [from, to)
};

std::vector<FinishedTrack> Simulate(const TrackerConfig& config, const std::vector<Walker>& walkers,
                                    double duration, double noise, unsigned seed = 1) {
  PeopleTracker tracker(config);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  for (int k = 0; k <= static_cast<int>(duration * 10); ++k) {
    const double t = 0.1 * k;
    std::vector<Eigen::Vector2d> z;
    for (const Walker& w : walkers) {
      if (t < w.from || t >= w.to) continue;
      z.push_back(w.start + t * w.velocity + Eigen::Vector2d(n(rng), n(rng)));
    }
    tracker.Process(config.detectors[0].name, t, z);
  }
  return tracker.TakeFinished(true);
}

// The walker a track follows; -1 if it jumps from one to another. Points where two walkers are
// too close together to tell (a crossing) say nothing either way.
int FollowedWalker(const FinishedTrack& track, const std::vector<Walker>& walkers) {
  int first = -1;
  for (const auto& p : track.points) {
    int best = -1;
    double best_d = 1e9, second_d = 1e9;
    for (size_t w = 0; w < walkers.size(); ++w) {
      const Eigen::Vector2d truth = walkers[w].start + p.t * walkers[w].velocity;
      const double d = (truth - Eigen::Vector2d(p.x, p.y)).norm();
      if (d < best_d) {
        second_d = best_d;
        best_d = d;
        best = static_cast<int>(w);
      } else {
        second_d = std::min(second_d, d);
      }
    }
    if (best_d > 0.5 || second_d < 1.0) continue;
    if (first < 0) first = best;
    if (best != first) return -1;
  }
  return first;
}

class PeopleTrackerTest : public ::testing::TestWithParam<std::tuple<FilterKind, Association>> {
 protected:
  TrackerConfig Config() const {
    TrackerConfig c;
    c.filter = std::get<0>(GetParam());
    c.detectors[0].association = std::get<1>(GetParam());
    c.detectors[0].noise_std = {0.08, 0.08};
    return c;
  }
};

TEST_P(PeopleTrackerTest, CrossingPeopleKeepTheirIdentities) {
  // Two people cross at (5, 5) at t = 5 s, at right angles.
  const std::vector<Walker> walkers = {{{0, 0}, {1.0, 1.0}}, {{10, 0}, {-1.0, 1.0}}};
  const auto tracks = Simulate(Config(), walkers, 10.0, 0.05);
  ASSERT_EQ(tracks.size(), 2u);
  std::set<int> followed;
  for (const auto& t : tracks) {
    const int w = FollowedWalker(t, walkers);
    EXPECT_GE(w, 0) << "track " << t.id << " switched people";
    followed.insert(w);
    EXPECT_GT(t.points.size(), 90u);
  }
  EXPECT_EQ(followed.size(), 2u);
}

TEST_P(PeopleTrackerTest, StandingPeopleAndFastWalkers) {
  const std::vector<Walker> walkers = {{{3, 3}, {0, 0}}, {{-5, 0}, {2.2, 0.0}}};
  const auto tracks = Simulate(Config(), walkers, 5.0, 0.05);
  ASSERT_EQ(tracks.size(), 2u);
  for (const auto& t : tracks) EXPECT_GE(FollowedWalker(t, walkers), 0);
}

TEST_P(PeopleTrackerTest, LeavingEndsATrackAndReturningStartsANewOne) {
  const std::vector<Walker> walkers = {{{0, 0}, {0.8, 0}, 0.0, 3.0}};
  std::vector<Walker> back = walkers;
  back.push_back({{0, 0}, {0.8, 0}, 8.0, 12.0});  // the same path, seen again later
  const auto tracks = Simulate(Config(), back, 12.0, 0.05);
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_LT(tracks[0].points.back().t, 3.1);
  EXPECT_GE(tracks[1].points.front().t, 8.0);
}

TEST_P(PeopleTrackerTest, FiftyPeopleAreAllTracked) {
  std::vector<Walker> walkers;
  for (int k = 0; k < 50; ++k) {
    walkers.push_back({{2.0 * (k % 10), 3.0 * (k / 10)}, {0.5 * std::cos(k), 0.5 * std::sin(k)}});
  }
  const auto tracks = Simulate(Config(), walkers, 4.0, 0.05);
  EXPECT_EQ(tracks.size(), 50u);
  int clean = 0;
  for (const auto& t : tracks) clean += FollowedWalker(t, walkers) >= 0;
  EXPECT_GE(clean, 48);
}

INSTANTIATE_TEST_SUITE_P(
    FiltersAndAssociations, PeopleTrackerTest,
    ::testing::Combine(::testing::Values(FilterKind::kUkf, FilterKind::kEkf, FilterKind::kParticle),
                       ::testing::Values(Association::kNearestNeighbour, Association::kNnJpda)));

TEST(PeopleTrackerRobustnessTest, ZeroDtDuplicatesBurstsAndLateDataAreHarmless) {
  TrackerConfig config;
  PeopleTracker tracker(config);
  for (int k = 0; k < 30; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector2d p(0.5 * t, 1.0);
    tracker.Process("default", t, {p, p, p + Eigen::Vector2d(0.01, 0)});  // duplicates
    tracker.Process("default", t, {p});                                   // dt = 0
    if (k % 5 == 0) tracker.Process("default", t - 0.3, {p});             // late
  }
  std::vector<Eigen::Vector2d> burst(400, Eigen::Vector2d(20, 20));
  tracker.Process("default", 3.0, burst);  // a burst of clutter in one place
  // One person, one track: the duplicates, repeats and the clutter burst made none.
  EXPECT_EQ(tracker.live_tracks().size(), 1u);
  EXPECT_THROW(tracker.Process("radar", 3.1, {}), InvalidInput);
  EXPECT_THROW(tracker.Process("default", NAN, {}), InvalidInput);
}

TEST(PeopleTrackerRobustnessTest, PolarDetectorsAndSeveralDetectorsTogether) {
  TrackerConfig config;
  DetectorModel laser{"legs", ObservationModel::kPolar, {0.05, 0.02}};
  config.detectors.push_back(laser);
  PeopleTracker tracker(config);
  const Eigen::Vector3d sensor(1.0, -1.0, M_PI / 2);  // facing +y
  for (int k = 0; k < 40; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector2d p(2.0 + 0.3 * t, 4.0);
    if (k % 2 == 0) tracker.Process("default", t, {p});
    const Eigen::Vector2d d = p - sensor.head<2>();
    tracker.Process("legs", t + 0.05, {{d.norm(), std::atan2(d.y(), d.x()) - sensor(2)}}, sensor);
  }
  const auto live = tracker.live_tracks();
  ASSERT_EQ(live.size(), 1u);
  EXPECT_NEAR(live[0].state(0), 2.0 + 0.3 * 3.95, 0.15);
  EXPECT_NEAR(live[0].state(2), 4.0, 0.15);
  EXPECT_NEAR(live[0].state(1), 0.3, 0.2);
}

TEST(PeopleTrackerTagsTest, TrajectoryPointsCarryTheTagsOfTheirDetections) {
  TrackerConfig config;
  PeopleTracker tracker(config);
  // Two people 4 m apart; tag = 1000 * person + frame.
  for (int k = 0; k < 60; ++k) {
    const double t = 0.1 * k;
    const std::vector<Eigen::Vector2d> z = {{0.5 * t, 0.0}, {0.5 * t, 4.0}};
    const std::vector<int64_t> tags = {k, 1000 + k};
    tracker.Process("default", t, z, Eigen::Vector3d::Zero(), tags);
  }
  // History of at least 2 s leaves the live tracks, which keep running.
  const auto history = tracker.TakeHistory(2.0);
  ASSERT_EQ(history.size(), 2u);
  EXPECT_EQ(tracker.live_tracks().size(), 2u);
  EXPECT_TRUE(tracker.TakeHistory(2.0).empty());
  for (const auto& track : history) {
    const int64_t person = track.points.front().tag / 1000;
    ASSERT_EQ(track.points.size(), 60u);  // seq_size hits from the chain, then one per frame
    for (size_t k = 0; k < track.points.size(); ++k) {
      EXPECT_EQ(track.points[k].tag, person * 1000 + static_cast<int64_t>(k));
      EXPECT_GT(track.points[k].variance, 0.0);
    }
    EXPECT_NEAR(track.points.back().vx, 0.5, 0.1);
    EXPECT_NEAR(track.points.back().vy, 0.0, 0.1);
  }
  const std::vector<Eigen::Vector2d> one = {{0, 0}};
  const std::vector<int64_t> two_tags = {1, 2};
  EXPECT_THROW(tracker.Process("default", 7.0, one, Eigen::Vector3d::Zero(), two_tags),
               InvalidInput);
}

}  // namespace
}  // namespace cleanmap::perception

#include "maps/track_fusion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cleanmap::maps {
namespace {

// A person walking along x at 1 m/s from (x0, y) over [t0, t1], seen every 0.1 s with noise.
std::vector<TrackPoint> Walk(double x0, double y, double t0, double t1, double noise,
                             std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, noise);
  std::vector<TrackPoint> out;
  for (double t = t0; t <= t1 + 1e-9; t += 0.1)
    out.push_back({t, x0 + (t - t0) + n(rng), y + n(rng)});
  return out;
}

TEST(TrackFusionTest, APersonTwoRobotsTrackAtOnceIsOnePersonOverBothTimes) {
  std::mt19937 rng(1);
  // Robot a sees the person over 0-20 s, robot b over 10-30 s; a second person walks 1 m away.
  const std::vector<std::vector<std::vector<TrackPoint>>> per_robot = {
      {Walk(0, 0, 0, 20, 0.05, rng), Walk(0, 1.0, 0, 30, 0.05, rng)},
      {Walk(10, 0, 10, 30, 0.05, rng)}};
  const auto people = FuseRobotTracks(per_robot);
  ASSERT_EQ(people.size(), 2u);
  const auto& fused =
      people[0].front().t == 0 && std::abs(people[0].front().y) < 0.5 ? people[0] : people[1];
  EXPECT_NEAR(fused.front().t, 0.0, 1e-9);
  EXPECT_NEAR(fused.back().t, 30.0, 1e-9);
  for (size_t k = 1; k < fused.size(); ++k) ASSERT_GT(fused[k].t, fused[k - 1].t);
  // Where both saw the person, the mean of the two.
  for (const TrackPoint& p : fused) EXPECT_NEAR(p.x, p.t, 0.2) << p.t;
}

TEST(TrackFusionTest, PeopleApartOrOneRobotsTracksAreNotFused) {
  std::mt19937 rng(2);
  // Side by side 0.7 m apart, each seen by one robot; and two of one robot's tracks that cross.
  const auto fused =
      FuseRobotTracks({{Walk(0, 0, 0, 20, 0.03, rng), Walk(0, 0.1, 5, 25, 0.03, rng)},
                       {Walk(0, 0.7, 0, 20, 0.03, rng)}});
  EXPECT_EQ(fused.size(), 3u);
  // Robot b's track between two of a's people who walk 0.3 m apart: it joins the closer one,
  // never both into one.
  const auto between =
      FuseRobotTracks({{Walk(0, 0, 0, 20, 0.0, rng), Walk(0, 0.3, 0, 20, 0.0, rng)},
                       {Walk(0, 0.1, 0, 20, 0.0, rng)}});
  EXPECT_EQ(between.size(), 2u);
  // Seen together for half a second only: too little to say it is the same person.
  const auto brief =
      FuseRobotTracks({{Walk(0, 0, 0, 10, 0.03, rng)}, {Walk(9.6, 0, 9.6, 20, 0.03, rng)}});
  EXPECT_EQ(brief.size(), 2u);
}

}  // namespace
}  // namespace cleanmap::maps

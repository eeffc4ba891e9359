#include "perception/tracking/track_duplicates.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cleanmap::perception {
namespace {

// A walk from (x0, y0) at (vx, vy), sampled at 10 Hz over [t0, t1]; `wobble` m of sideways
// estimate noise, alternating.
FinishedTrack Walk(int id, double t0, double t1, double x0, double y0, double vx, double vy,
                   double wobble = 0.0) {
  FinishedTrack track{id, {}};
  int k = 0;
  for (double t = t0; t <= t1 + 1e-9; t += 0.1, ++k) {
    const double side = (k % 2 == 0 ? 1.0 : -1.0) * wobble;
    track.points.push_back({t, x0 + vx * t, y0 + vy * t + side, vx, vy, 0.02, -1});
  }
  return track;
}

TEST(TrackDuplicatesTest, ASecondTrackOnAPersonAlreadyFollowedIsDropped) {
  // Someone walked for 20 s; for 1.5 s of it a second track followed them 0.2 m off.
  const std::vector<FinishedTrack> tracks = {Walk(3, 0.0, 20.0, 0, 0, 1.2, 0, 0.05),
                                             Walk(8, 6.0, 7.5, 0, 0.2, 1.2, 0, 0.05)};
  const auto kept = DropDuplicateTracks(tracks, DuplicateConfig{});
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].id, 3);
  EXPECT_EQ(kept[0].points.size(), 201u);
}

TEST(TrackDuplicatesTest, PeopleWalkingTogetherAreTwo) {
  // A couple 0.6 m apart, shoulder to shoulder; and a child 0.35 m off for a moment only.
  const std::vector<FinishedTrack> tracks = {Walk(1, 0.0, 30.0, 0, 0, 1.0, 0, 0.05),
                                             Walk(2, 2.0, 25.0, 0, 0.6, 1.0, 0, 0.05)};
  EXPECT_EQ(DropDuplicateTracks(tracks, DuplicateConfig{}).size(), 2u);
  // 0.35 m off for 1 s of a 10 s track: the rest of it is someone else's walk.
  FinishedTrack child = Walk(5, 10.0, 20.0, 0, 2.0, 1.0, 0);
  for (auto& p : child.points) {
    if (p.t >= 12.0 && p.t < 13.0) p.y = 0.35;
  }
  EXPECT_EQ(DropDuplicateTracks({tracks[0], child}, DuplicateConfig{}).size(), 2u);
}

TEST(TrackDuplicatesTest, TheLongerTrackIsKeptWhicheverComesFirst) {
  // The shorter one started first and was taken over: the one with more points stays.
  const std::vector<FinishedTrack> tracks = {Walk(2, 0.3, 2.5, 0, 0.1, 1.0, 0),
                                             Walk(4, 0.5, 12.0, 0, 0, 1.0, 0)};
  const auto kept = DropDuplicateTracks(tracks, DuplicateConfig{});
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].id, 4);
}

TEST(TrackDuplicatesTest, APieceThatOutlivesTheOtherIsItsOwn) {
  // 1 s alongside, then 4 s on its own after the first track ended: not a duplicate.
  const std::vector<FinishedTrack> tracks = {Walk(1, 0.0, 10.0, 0, 0, 1.0, 0),
                                             Walk(2, 9.0, 14.0, 0, 0.1, 1.0, 0)};
  EXPECT_EQ(DropDuplicateTracks(tracks, DuplicateConfig{}).size(), 2u);
  DuplicateConfig off;
  off.enabled = false;
  const std::vector<FinishedTrack> twice = {Walk(3, 0.0, 20.0, 0, 0, 1.2, 0),
                                            Walk(8, 6.0, 7.5, 0, 0.2, 1.2, 0)};
  EXPECT_EQ(DropDuplicateTracks(twice, off).size(), 2u);
}

}  // namespace
}  // namespace cleanmap::perception

#include "perception/tracking/track_stitching.h"

#include <gtest/gtest.h>

namespace cleanmap::perception {
namespace {

// A piece of a walk from (x0, y0) at (vx, vy), sampled at 10 Hz over [t0, t1].
FinishedTrack Piece(int id, double t0, double t1, double x0, double y0, double vx, double vy) {
  FinishedTrack track{id, {}};
  for (double t = t0; t <= t1 + 1e-9; t += 0.1) {
    track.points.push_back({t, x0 + vx * t, y0 + vy * t, vx, vy, 0.02, -1});
  }
  return track;
}

// Each track's points keep the y of its first: no piece of another person (at another y) joined.
void ExpectEachOnItsOwnLine(const std::vector<FinishedTrack>& tracks) {
  for (const FinishedTrack& t : tracks) {
    for (const auto& p : t.points) EXPECT_DOUBLE_EQ(p.y, t.points.front().y) << "track " << t.id;
  }
}

TEST(TrackStitchingTest, APersonHiddenForTwoSecondsIsOneTrack) {
  // Walking along x at 1.2 m/s, hidden 4.0-6.0 s and 9.0-10.2 s.
  std::vector<FinishedTrack> pieces = {Piece(7, 0.0, 4.0, 0, 0, 1.2, 0),
                                       Piece(9, 6.0, 9.0, 0, 0, 1.2, 0),
                                       Piece(12, 10.2, 15.0, 0, 0, 1.2, 0)};
  const auto tracks = StitchTracks(pieces, StitchingConfig{});
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].id, 7);
  EXPECT_EQ(tracks[0].points.size(), 41u + 31u + 49u);
  for (size_t k = 1; k < tracks[0].points.size(); ++k) {
    EXPECT_GT(tracks[0].points[k].t, tracks[0].points[k - 1].t);
  }
}

TEST(TrackStitchingTest, PeopleWalkingSideBySideKeepTheirOwnPieces) {
  // Two people 1.0 m apart, both hidden for a second at different times; the pieces given in an
  // order that does not help.
  std::vector<FinishedTrack> pieces = {
      Piece(4, 6.5, 12.0, 0, 1.0, 1.0, 0), Piece(1, 0.0, 5.0, 0, 0, 1.0, 0),
      Piece(3, 6.0, 12.0, 0, 0, 1.0, 0), Piece(2, 0.0, 5.5, 0, 1.0, 1.0, 0)};
  const auto tracks = StitchTracks(pieces, StitchingConfig{});
  ASSERT_EQ(tracks.size(), 2u);
  ExpectEachOnItsOwnLine(tracks);
}

TEST(TrackStitchingTest, LongGapsAndImpossibleWalksStayApart) {
  const std::vector<FinishedTrack> too_long = {Piece(1, 0.0, 4.0, 0, 0, 1.0, 0),
                                               Piece(2, 13.0, 16.0, 0, 0, 1.0, 0)};
  EXPECT_EQ(StitchTracks(too_long, StitchingConfig{}).size(), 2u);
  // 0.5 s later, 3 m to the side of where the first was heading.
  const std::vector<FinishedTrack> elsewhere = {Piece(1, 0.0, 4.0, 0, 0, 1.0, 0),
                                                Piece(2, 4.5, 8.0, 0, 3.0, 1.0, 0)};
  EXPECT_EQ(StitchTracks(elsewhere, StitchingConfig{}).size(), 2u);
  // Overlapping in time: two people, however close.
  const std::vector<FinishedTrack> overlapping = {Piece(1, 0.0, 4.0, 0, 0, 1.0, 0),
                                                  Piece(2, 3.5, 8.0, 0, 0.3, 1.0, 0)};
  EXPECT_EQ(StitchTracks(overlapping, StitchingConfig{}).size(), 2u);
  StitchingConfig off;
  off.enabled = false;
  const std::vector<FinishedTrack> joinable = {Piece(1, 0.0, 4.0, 0, 0, 1.0, 0),
                                               Piece(2, 5.0, 8.0, 0, 0, 1.0, 0)};
  EXPECT_EQ(StitchTracks(joinable, off).size(), 2u);
  EXPECT_EQ(StitchTracks(joinable, StitchingConfig{}).size(), 1u);
}

TEST(TrackStitchingTest, AmbiguousContinuationsAreNotGuessed) {
  // One walker hidden for a second, and two pieces start where they would be, 0.4 m apart: either
  // could be them (two people walking together), so neither is joined.
  const std::vector<FinishedTrack> pieces = {Piece(1, 0.0, 5.0, 0, 0, 1.0, 0),
                                             Piece(2, 6.0, 9.0, 0, 0.2, 1.0, 0),
                                             Piece(3, 6.0, 9.0, 0, -0.2, 1.0, 0)};
  EXPECT_EQ(StitchTracks(pieces, StitchingConfig{}).size(), 3u);
  StitchingConfig greedy;
  greedy.ambiguity_ratio = 1.0;  // without the test the nearer one is taken
  EXPECT_EQ(StitchTracks(pieces, greedy).size(), 2u);
}

TEST(TrackStitchingTest, APersonWhoStopsBehindAShelfIsStillJoined) {
  // Walks at 1.4 m/s, is hidden 2.5 s during which they stop, and stands: extrapolation is capped
  // and the radius grows with the gap.
  FinishedTrack walking = Piece(1, 0.0, 3.0, 0, 0, 1.4, 0);
  FinishedTrack standing{2, {}};
  for (double t = 5.5; t < 9.0; t += 0.1) standing.points.push_back({t, 4.6, 0.1, 0, 0, 0.02, -1});
  EXPECT_EQ(StitchTracks({walking, standing}, StitchingConfig{}).size(), 1u);
}

TEST(TrackStitchingTest, SomeoneLostAndFoundAgainWhileStandingIsOneTrack) {
  // Stands half hidden near (3, 1) and is lost three times (each piece's position a little
  // off): each piece could go on to any later one, and none of those ways on is another
  // person's.
  std::vector<FinishedTrack> pieces = {
      Piece(1, 0.0, 2.0, 3.0, 1, 0, 0), Piece(2, 3.5, 5.0, 3.1, 1, 0, 0),
      Piece(3, 6.0, 6.8, 2.95, 1, 0, 0), Piece(4, 8.5, 12.0, 3.05, 1, 0, 0)};
  const auto tracks = StitchTracks(pieces, StitchingConfig{});
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].points.size(), 21u + 16u + 9u + 36u);
  // Someone standing beside them, never lost, stays their own track.
  pieces.push_back(Piece(5, 3.0, 12.0, 3, 1.3, 0, 0));
  const auto two = StitchTracks(pieces, StitchingConfig{});
  ASSERT_EQ(two.size(), 2u);
  ExpectEachOnItsOwnLine(two);
}

}  // namespace
}  // namespace cleanmap::perception

#include "perception/tracking/reidentification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

namespace cleanmap::perception {
namespace {

// One encounter: standing or walking near (x, y) over [t0, t1], sampled at 2 Hz.
FinishedTrack Encounter(int id, double t0, double t1, double x, double y) {
  FinishedTrack track{id, {}};
  for (double t = t0; t <= t1 + 1e-9; t += 0.5) {
    track.points.push_back({t, x + 0.3 * (t - t0), y, 0.3, 0.0, 0.02, -1});
  }
  return track;
}

// The appearance of `looks` detections of someone `height` tall wearing `legs` and `torso`, each
// look as noisy as the simulated lidar's (measured: a few points of reflectivity, 5-10 cm of
// height).
PieceAppearance Seen(double height, double legs, double torso, int looks, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Look> seen;
  for (int k = 0; k < looks; ++k) {
    seen.push_back({height + 0.07 * noise(rng), legs + 3.0 * noise(rng), torso + 2.5 * noise(rng)});
  }
  return SummariseLooks(seen);
}

TEST(ReidentificationTest, EncountersOfOnePersonMinutesApartBecomeOneTrack) {
  // Two shoppers met three and two times by a robot going up and down the aisles, in an order
  // that does not help.
  std::vector<FinishedTrack> tracks = {Encounter(5, 200, 215, 30, 4), Encounter(1, 0, 12, 2, 2),
                                       Encounter(2, 4, 18, 6, 8), Encounter(3, 70, 85, 20, 10),
                                       Encounter(4, 95, 110, 12, 3)};
  const std::vector<PieceAppearance> looks = {Seen(1.80, 20, 60, 20, 1), Seen(1.80, 20, 60, 15, 2),
                                              Seen(1.65, 42, 22, 18, 3), Seen(1.80, 20, 60, 20, 4),
                                              Seen(1.65, 42, 22, 25, 5)};
  const auto people = JoinReappearances(tracks, looks, ReidentificationConfig{});
  ASSERT_EQ(people.size(), 2u);
  EXPECT_EQ(people[0].id, 1);
  EXPECT_EQ(people[1].id, 2);
  EXPECT_EQ(people[0].points.size(), 25u + 31u + 31u);  // encounters 1, 3 and 5 in time order
  for (size_t k = 1; k < people[0].points.size(); ++k) {
    EXPECT_GT(people[0].points[k].t, people[0].points[k - 1].t);
  }
  EXPECT_EQ(people[1].points.size(), 29u + 31u);
  ReidentificationConfig off;
  off.enabled = false;
  EXPECT_EQ(JoinReappearances(tracks, looks, off).size(), 5u);
}

PieceAppearance Exactly(double height, double legs, double torso) {
  return {{height, legs, torso}, 20};
}

TEST(ReidentificationTest, EveryEncounterJoinsOnePersonNotTheTwoThatLookMostAlike) {
  // Met four times; the first and the last encounter look the most alike (the same side of the
  // shopper, the same light), the middle two a little less. Joining each end to the start that
  // looks most alike would join the first to the last and leave the middle two as a second
  // "person".
  std::vector<FinishedTrack> tracks = {Encounter(1, 0, 10, 0, 0), Encounter(2, 60, 70, 5, 0),
                                       Encounter(3, 120, 130, 10, 0), Encounter(4, 180, 190, 0, 5)};
  const std::vector<PieceAppearance> looks = {Exactly(1.80, 20, 60), Exactly(1.76, 24, 57),
                                              Exactly(1.78, 23, 58), Exactly(1.80, 20, 60.5)};
  const auto people = JoinReappearances(tracks, looks, ReidentificationConfig{});
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(people[0].id, 1);
  ASSERT_EQ(people[0].points.size(), 4u * 21u);
  for (size_t k = 1; k < people[0].points.size(); ++k) {
    EXPECT_GT(people[0].points[k].t, people[0].points[k - 1].t);
  }
  // Someone else, dressed differently, met between them changes nothing.
  tracks.push_back(Encounter(5, 90, 100, 8, 0));
  std::vector<PieceAppearance> with_other = looks;
  with_other.push_back(Exactly(1.60, 45, 15));
  EXPECT_EQ(JoinReappearances(tracks, with_other, ReidentificationConfig{}).size(), 2u);
}

TEST(ReidentificationTest, LookalikesSeenAtOnceGoToTheCloserOrWhenCautiousToNeither) {
  // Someone leaves; a minute later two people dressed alike are seen at once. By default the one
  // who looks more like them is them; with a cautious ambiguity ratio either could be, so
  // neither is.
  std::vector<FinishedTrack> tracks = {Encounter(1, 0, 10, 0, 0), Encounter(2, 70, 90, 10, 0),
                                       Encounter(3, 75, 95, 0, 10)};
  const std::vector<PieceAppearance> looks = {Seen(1.75, 30, 50, 20, 1), Seen(1.76, 30, 50, 20, 2),
                                              Seen(1.74, 31, 51, 20, 3)};
  const ReidentificationConfig config;
  const auto guessed = JoinReappearances(tracks, looks, config);
  ASSERT_EQ(guessed.size(), 2u);
  const bool second_closer = AppearanceDistance(looks[0], looks[1], config) <
                             AppearanceDistance(looks[0], looks[2], config);
  EXPECT_EQ(guessed[0].points.back().t, second_closer ? 90.0 : 95.0);
  ReidentificationConfig cautious;
  cautious.ambiguity_ratio = 0.5;
  EXPECT_EQ(JoinReappearances(tracks, looks, cautious).size(), 3u);
  // Dressed differently, the one who looks the same is them.
  const std::vector<PieceAppearance> apart = {Seen(1.75, 30, 50, 20, 1), Seen(1.76, 30, 50, 20, 2),
                                              Seen(1.74, 10, 75, 20, 3)};
  const auto people = JoinReappearances(tracks, apart, ReidentificationConfig{});
  ASSERT_EQ(people.size(), 2u);
  EXPECT_EQ(people[0].points.back().t, 90.0);
}

TEST(ReidentificationTest, NoOneIsJoinedAcrossAnImpossibleWalkOrOnAGlimpse) {
  // 40 m in 10 s is no walk; two looks at the torso are not enough to know anyone by.
  std::vector<FinishedTrack> tracks = {Encounter(1, 0, 10, 0, 0), Encounter(2, 20, 30, 40, 0),
                                       Encounter(3, 100, 110, 0, 5)};
  const std::vector<PieceAppearance> far = {Seen(1.75, 30, 50, 20, 1), Seen(1.75, 30, 50, 20, 2),
                                            Seen(1.75, 10, 80, 20, 3)};
  EXPECT_EQ(JoinReappearances(tracks, far, ReidentificationConfig{}).size(), 3u);
  const std::vector<PieceAppearance> glimpse = {
      Seen(1.75, 30, 50, 20, 1), Seen(1.75, 10, 80, 20, 2), Seen(1.75, 30, 50, 2, 3)};
  EXPECT_EQ(JoinReappearances(tracks, glimpse, ReidentificationConfig{}).size(), 3u);
}

TEST(ReidentificationTest, AppearanceIsTheMedianOfWhatWasSeen) {
  const double nan = std::nan("");
  const std::vector<Look> looks = {
      {1.70, 20, 55}, {nan, 22, 50}, {1.80, 90, 52}, {1.75, nan, nan}, {nan, 21, 53}};
  const PieceAppearance a = SummariseLooks(looks);
  EXPECT_EQ(a.looks, 4);  // those that saw the torso
  EXPECT_DOUBLE_EQ(a.median.height, 1.75);
  EXPECT_DOUBLE_EQ(a.median.legs, 22);  // a trolley's return (90) does not move it far
  EXPECT_DOUBLE_EQ(a.median.torso, 53);
  // Compared on the fields both have, the torso always among them.
  PieceAppearance no_torso = a;
  no_torso.median.torso = nan;
  EXPECT_TRUE(std::isinf(AppearanceDistance(a, no_torso, ReidentificationConfig{})));
  PieceAppearance no_height = a;
  no_height.median.height = nan;
  EXPECT_DOUBLE_EQ(AppearanceDistance(a, no_height, ReidentificationConfig{}), 0.0);
}

}  // namespace
}  // namespace cleanmap::perception

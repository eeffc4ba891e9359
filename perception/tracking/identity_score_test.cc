#include "perception/tracking/identity_score.h"

#include <gtest/gtest.h>

namespace cleanmap::perception {
namespace {

TEST(IdentityScoreTest, AssignmentFindsTheCheapestOneToOneMatch) {
  // Greedy (row 0 takes its cheapest column 0) would cost 1 + 10; the optimum is 2 + 3.
  const std::vector<std::vector<double>> cost = {{1, 2, 9}, {10, 3, 9}};
  const auto match = MinCostAssignment(cost);
  ASSERT_EQ(match.size(), 2u);
  EXPECT_EQ(match[0], 0);
  EXPECT_EQ(match[1], 1);
  const std::vector<std::vector<double>> crossed = {{4, 1, 3}, {2, 0, 5}, {3, 2, 2}};
  const auto best = MinCostAssignment(crossed);
  EXPECT_EQ(best, (std::vector<int>{1, 0, 2}));  // 1 + 2 + 2 = 5, the minimum of the 6
}

TEST(IdentityScoreTest, PerfectTracksScoreOne) {
  MotFrames truth, tracks;
  for (int k = 0; k < 10; ++k) {
    truth[k] = {{1, 0.1 * k, 0}, {2, 5, 0.1 * k}};
    tracks[k] = {{7, 0.1 * k + 0.05, 0}, {8, 5, 0.1 * k}};
  }
  const IdentityScore s = ScoreIdentities(truth, tracks);
  EXPECT_EQ(s.idtp, 20);
  EXPECT_EQ(s.idfp, 0);
  EXPECT_EQ(s.idfn, 0);
  EXPECT_DOUBLE_EQ(s.idf1(), 1.0);
}

TEST(IdentityScoreTest, APersonCutInTwoTracksLosesTheShorterPiece) {
  // One person for 10 frames, tracked as id 1 for 6 frames and then id 2 for 4: MOTA counts one
  // switch, IDF1 keeps the longer piece (6 frames) and charges the other 4 both ways.
  MotFrames truth, tracks;
  for (int k = 0; k < 10; ++k) {
    truth[k] = {{1, 0.3 * k, 0}};
    tracks[k] = {{k < 6 ? 1 : 2, 0.3 * k, 0.1}};
  }
  const IdentityScore s = ScoreIdentities(truth, tracks);
  EXPECT_EQ(s.idtp, 6);
  EXPECT_EQ(s.idfn, 4);
  EXPECT_EQ(s.idfp, 4);
  EXPECT_NEAR(s.idf1(), 12.0 / 20.0, 1e-12);
  EXPECT_EQ(ScoreClearMot(truth, tracks).identity_switches, 1);
}

TEST(IdentityScoreTest, TracksFarFromEveryoneAreFalsePositives) {
  MotFrames truth, tracks;
  for (int k = 0; k < 4; ++k) {
    truth[k] = {{1, 0, 0}};
    tracks[k] = {{1, 0, 0}, {2, 10, 10}};
  }
  tracks[4] = {{3, 0, 0}};  // a frame the truth does not have
  const IdentityScore s = ScoreIdentities(truth, tracks);
  EXPECT_EQ(s.idtp, 4);
  EXPECT_EQ(s.idfn, 0);
  EXPECT_EQ(s.idfp, 5);
  EXPECT_NEAR(s.idp(), 4.0 / 9.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.idr(), 1.0);
}

}  // namespace
}  // namespace cleanmap::perception

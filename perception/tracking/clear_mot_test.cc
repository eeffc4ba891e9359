#include "perception/tracking/clear_mot.h"

#include <gtest/gtest.h>

namespace cleanmap::perception {
namespace {

TEST(ClearMotTest, CountsMissesFalsePositivesAndSwitches) {
  MotFrames truth, hyp;
  for (int k = 0; k < 4; ++k) {
    const double t = k;
    truth[t] = {{1, 0.0 + k, 0.0}, {2, 0.0 + k, 5.0}};
  }
  hyp[0] = {{10, 0.1, 0.0}, {20, 0.0, 5.1}};  // both matched
  hyp[1] = {{10, 1.1, 0.0}};                  // person 2 missed
  hyp[2] = {
      {10, 2.0, 0.1}, {30, 2.0, 5.0}, {40, 9, 9}};  // person 2 now hypothesis 30: a switch; 40 FP
  hyp[3] = {{10, 3.0, 0.0}, {30, 3.0, 5.0}};
  const ClearMot s = ScoreClearMot(truth, hyp, 0.5);
  EXPECT_EQ(s.ground_truth, 8);
  EXPECT_EQ(s.matches, 7);
  EXPECT_EQ(s.misses, 1);
  EXPECT_EQ(s.false_positives, 1);
  EXPECT_EQ(s.identity_switches, 1);
  EXPECT_DOUBLE_EQ(s.mota(), 1.0 - 3.0 / 8.0);
  EXPECT_NEAR(s.motp(), (0.1 + 0.1 + 0.1 + 0.1) / 7.0, 1e-12);
}

TEST(ClearMotTest, PerfectTrackingScoresOne) {
  MotFrames truth;
  for (int k = 0; k < 10; ++k) truth[k] = {{1, 0.1 * k, 0}, {2, 0.1 * k, 3}};
  const ClearMot s = ScoreClearMot(truth, truth);
  EXPECT_DOUBLE_EQ(s.mota(), 1.0);
  EXPECT_DOUBLE_EQ(s.motp(), 0.0);
}

}  // namespace
}  // namespace cleanmap::perception

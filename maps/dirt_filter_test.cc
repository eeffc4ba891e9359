#include "maps/dirt_filter.h"

#include <gtest/gtest.h>

namespace cleanmap::maps {
namespace {

TEST(DirtFilterTest, MedianKeepsPersistentDirtAndDropsTransientHighlights) {
  const geometry::GridGeometry g(0.2);
  std::vector<DirtObservation> obs;
  // Cell (0,0): real dirt, seen dirty in 4 of 5 frames.
  for (int k = 0; k < 5; ++k) obs.push_back({100.0 + k, 0.05, 0.05, 10.0 + k, k != 2});
  // Cell (1,0): a specular highlight in 1 of 5 frames.
  for (int k = 0; k < 5; ++k) obs.push_back({100.0 + k, 0.25, 0.05, k == 3 ? 40.0 : 1.0, k == 3});
  // Cell (2,0): a tie (1 of 2) is not yet dirt.
  obs.push_back({100, 0.45, 0.05, 8.0, true});
  obs.push_back({101, 0.45, 0.05, 2.0, false});
  const auto states = MedianFilterDirt(g, obs);
  ASSERT_EQ(states.size(), 3u);
  EXPECT_EQ(states[0].cell, (geometry::CellIndex{0, 0}));
  EXPECT_TRUE(states[0].dirty);
  EXPECT_DOUBLE_EQ(states[0].median_score, 12.0);
  EXPECT_DOUBLE_EQ(states[0].median_t, 102.0);
  EXPECT_EQ(states[0].observations, 5);
  EXPECT_EQ(states[0].dirty_observations, 4);
  EXPECT_FALSE(states[1].dirty);
  EXPECT_DOUBLE_EQ(states[1].median_score, 1.0);
  EXPECT_FALSE(states[2].dirty);
  EXPECT_DOUBLE_EQ(states[2].median_score, 5.0);
  EXPECT_DOUBLE_EQ(states[2].median_t, 100.0);
}

TEST(DirtFilterTest, OrderOfObservationsDoesNotMatter) {
  const geometry::GridGeometry g(0.2);
  std::vector<DirtObservation> obs = {
      {5, -0.1, -0.1, 3, true}, {1, -0.1, -0.1, 9, false}, {3, -0.1, -0.1, 4, true}};
  auto reversed = obs;
  std::reverse(reversed.begin(), reversed.end());
  const auto a = MedianFilterDirt(g, obs);
  const auto b = MedianFilterDirt(g, reversed);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].cell, (geometry::CellIndex{-1, -1}));
  EXPECT_EQ(a[0].dirty, b[0].dirty);
  EXPECT_DOUBLE_EQ(a[0].median_score, 4.0);
  EXPECT_DOUBLE_EQ(a[0].median_t, 3.0);
  EXPECT_DOUBLE_EQ(b[0].median_t, 3.0);
}

// Passes minutes apart are judged apart: a spill scrubbed on the first pass is clean on the way
// back, one made after the first pass was not there then; either way the mission found dirt.
TEST(DirtFilterTest, EachPassIsJudgedOnItsOwn) {
  const geometry::GridGeometry g(0.2);
  std::vector<DirtObservation> obs;
  // Cell (0,0): dirty twice on the first pass, clean three times on a pass 200 s later.
  obs.push_back({100, 0.05, 0.05, 50.0, true});
  obs.push_back({101, 0.05, 0.05, 60.0, true});
  for (int k = 0; k < 3; ++k) obs.push_back({300.0 + k, 0.05, 0.05, 1.0, false});
  // Cell (1,0): clean three times, then a spill: dirty twice, 200 s later.
  for (int k = 0; k < 3; ++k) obs.push_back({100.0 + k, 0.25, 0.05, 2.0, false});
  obs.push_back({300, 0.25, 0.05, 70.0, true});
  obs.push_back({301, 0.25, 0.05, 80.0, true});
  // Cell (2,0): a highlight on one pass (1 of 3), clean on the other.
  obs.push_back({100, 0.45, 0.05, 40.0, true});
  obs.push_back({101, 0.45, 0.05, 1.0, false});
  obs.push_back({102, 0.45, 0.05, 1.0, false});
  obs.push_back({300, 0.45, 0.05, 3.0, false});
  const auto states = MedianFilterDirt(g, obs);
  ASSERT_EQ(states.size(), 3u);
  EXPECT_TRUE(states[0].dirty);
  EXPECT_DOUBLE_EQ(states[0].median_score, 55.0);
  EXPECT_DOUBLE_EQ(states[0].median_t, 100.0);
  EXPECT_EQ(states[0].observations, 5);
  EXPECT_TRUE(states[1].dirty);
  EXPECT_DOUBLE_EQ(states[1].median_t, 300.0);
  EXPECT_FALSE(states[2].dirty);
  EXPECT_DOUBLE_EQ(states[2].median_score, 3.0);  // the last pass's
  // One pass only, as the median of all (the gap is longer than the mission).
  EXPECT_FALSE(MedianFilterDirt(g, obs, 1e9)[0].dirty);
}

// Votes weigh by the pixels each frame judged, up to a cell seen well (400): the robot's near
// view of a spill outweighs a far glimpse of the cell's edge (240 pixels), where one vote each
// would be a tie; a nearer view does not outweigh one that saw the cell well, and equal weights
// keep the tie clean.
TEST(DirtFilterTest, AGlimpseWeighsLessThanAGoodView) {
  const geometry::GridGeometry g(0.2);
  const std::vector<DirtObservation> spill = {{100, 0.05, 0.05, 3.0, false, 240},
                                              {101, 0.05, 0.05, 28.0, true, 1000}};
  const auto states = MedianFilterDirt(g, spill);
  ASSERT_EQ(states.size(), 1u);
  EXPECT_TRUE(states[0].dirty);
  EXPECT_EQ(states[0].dirty_observations, 1);
  std::vector<DirtObservation> unweighted = spill;
  for (auto& o : unweighted) o.samples = 1;
  EXPECT_FALSE(MedianFilterDirt(g, unweighted)[0].dirty);
  // A joint at the image's near edge (900 pixels) against a good view of the cell (500): a tie.
  const std::vector<DirtObservation> joint = {{100, 0.05, 0.05, 4.0, true, 900},
                                              {101, 0.05, 0.05, 3.0, false, 500}};
  EXPECT_FALSE(MedianFilterDirt(g, joint)[0].dirty);
  // A near highlight (one frame) against two views as near: clean.
  const std::vector<DirtObservation> glare = {{100, 0.05, 0.05, 40.0, true, 900},
                                              {101, 0.05, 0.05, 1.0, false, 800},
                                              {102, 0.05, 0.05, 1.0, false, 700}};
  EXPECT_FALSE(MedianFilterDirt(g, glare)[0].dirty);
}

}  // namespace
}  // namespace cleanmap::maps

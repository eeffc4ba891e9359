#include "perception/lidar/detection_eval.h"

#include <gtest/gtest.h>

#include <fstream>

#include "common/errors.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::perception {
namespace {

Box3 Box(float x0, float y0, float z0, float x1, float y1, float z1) {
  Box3 b;
  b.min = {x0, y0, z0};
  b.max = {x1, y1, z1};
  return b;
}

TEST(DetectionEvalTest, IouOfAxisAlignedBoxes) {
  const Box3 a = Box(0, 0, 0, 1, 1, 2);
  EXPECT_DOUBLE_EQ(BoxIou(a, a), 1.0);
  EXPECT_DOUBLE_EQ(BoxIou(a, Box(0.5f, 0, 0, 1.5f, 1, 2)), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(BoxIou(a, Box(2, 2, 2, 3, 3, 3)), 0.0);
}

TEST(DetectionEvalTest, MatchesOneToOneAndCountsTheFourCases) {
  const std::vector<Box3> truth = {Box(0, 0, 0, 0.5f, 0.5f, 1.8f), Box(3, 0, 0, 3.5f, 0.5f, 1.7f),
                                   Box(6, 0, 0, 6.5f, 0.5f, 1.7f)};
  const std::vector<ScoredCandidate> candidates = {
      {Box(0, 0, 0.1f, 0.5f, 0.5f, 1.8f), true},   // TP
      {Box(0.05f, 0, 0, 0.5f, 0.5f, 1.8f), true},  // duplicate of the same person: FP
      {Box(3, 0, 0, 3.5f, 0.5f, 1.7f), false},     // person rejected: FN (not TN)
      {Box(10, 0, 0, 10.5f, 0.5f, 1.0f), false},   // bin rejected: TN
      {Box(12, 0, 0, 12.5f, 0.5f, 1.0f), true}};   // bin accepted: FP
  const DetectionScore s = ScoreFrame(truth, candidates);
  EXPECT_EQ(s.true_positives, 1);
  EXPECT_EQ(s.false_positives, 2);
  EXPECT_EQ(s.true_negatives, 1);
  EXPECT_EQ(s.false_negatives, 2);  // the rejected one and the never-clustered one
  EXPECT_DOUBLE_EQ(s.precision(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.recall(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.accuracy(), 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.f1(), 2.0 / 6.0);
}

TEST(DetectionEvalTest, ReadsLcasLabelsAndBoxCsv) {
  testing::TempDir dir("eval_test");
  std::ofstream(dir.File("frame.txt")) << "pedestrian 5.1 2.0 -0.3 4.9 1.8 -1.1 5.3 2.2 0.5 0\n"
                                       << "group 8 8 0 7 7 -1 9 9 1 1\n";
  const auto boxes = ReadLcasLabels(dir.File("frame.txt"));
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_FLOAT_EQ(boxes[0].min.x(), 4.9f);
  EXPECT_FLOAT_EQ(boxes[0].max.z(), 0.5f);
  std::ofstream(dir.File("bad.txt")) << "pedestrian 1 2 3\n";
  EXPECT_THROW(ReadLcasLabels(dir.File("bad.txt")), InvalidInput);
  std::ofstream(dir.File("boxes.csv")) << "frame,min_x,min_y,min_z,max_x,max_y,max_z\n"
                                       << "a,0,0,0,1,1,1\na,2,2,0,3,3,1\nb,0,0,0,1,1,1\n";
  const auto frames = ReadBoxCsv(dir.File("boxes.csv"));
  EXPECT_EQ(frames.at("a").size(), 2u);
  EXPECT_EQ(frames.at("b").size(), 1u);
}

}  // namespace
}  // namespace cleanmap::perception

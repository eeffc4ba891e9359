#include "perception/floor/dirt_eval.h"

#include <gtest/gtest.h>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

TEST(DirtEvaluationTest, AucRocAndIouOnKnownScores) {
  // Four pixels: dirt scores 0.9 and 0.4, clean scores 0.6 and 0.1; one pixel not evaluated.
  Image<float, 1> score(5, 1);
  score.data = {0.9f, 0.4f, 0.6f, 0.1f, 5.0f};
  MaskImage truth(5, 1), decision(5, 1), evaluated(5, 1, 255);
  truth.data = {255, 255, 0, 0, 255};
  decision.data = {255, 0, 255, 0, 255};
  evaluated.data[4] = 0;
  DirtEvaluation e;
  e.Add(score, truth, decision, evaluated);
  EXPECT_EQ(e.positives(), 2);
  EXPECT_EQ(e.negatives(), 2);
  // Pairs (dirt > clean): 0.9>0.6, 0.9>0.1, 0.4>0.1, not 0.4>0.6: 3 of 4.
  EXPECT_DOUBLE_EQ(e.Auc(), 0.75);
  EXPECT_DOUBLE_EQ(e.Iou(), 1.0 / 3.0);  // intersection {0}, union {0, 1, 2}
  const auto roc = e.Roc(4);
  ASSERT_EQ(roc.size(), 4u);
  EXPECT_DOUBLE_EQ(roc.front().tpr, 0.5);  // threshold 0.9
  EXPECT_DOUBLE_EQ(roc.front().fpr, 0.0);
  EXPECT_DOUBLE_EQ(roc.back().tpr, 1.0);  // threshold 0.1: everything
  EXPECT_DOUBLE_EQ(roc.back().fpr, 1.0);
  MaskImage wrong(4, 1);
  EXPECT_THROW(e.Add(score, wrong, decision, evaluated), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::perception

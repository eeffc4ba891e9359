// Pixel-level evaluation of dirt detection against ground-truth masks: the ROC over score
// thresholds (true and false positive rates), its area, and the recall, false-positive rate and
// IoU of the detector's decision.
#pragma once

#include <vector>

#include "perception/floor/dirt_detector.h"

namespace cleanmap::perception {

struct RocPoint {
  double threshold = 0, tpr = 0, fpr = 0;
};

class DirtEvaluation {
 public:
  // Adds one image: scores of the evaluated pixels (`evaluated` non-zero, e.g. the floor), the
  // truth (non-zero = dirt) and the detector's decision (non-zero = dirt).
  void Add(const Image<float, 1>& score, const MaskImage& truth, const MaskImage& decision,
           const MaskImage& evaluated);

  std::vector<RocPoint> Roc(int points = 50) const;  // thresholds from high to low
  double Auc() const;                                // exact, over all distinct scores
  double Iou() const;
  double Recall() const;             // of the dirt pixels, the share the decision marks
  double FalsePositiveRate() const;  // of the clean pixels, the share the decision marks
  int64_t positives() const { return positives_; }
  int64_t negatives() const { return negatives_; }

 private:
  std::vector<std::pair<float, bool>> samples_;  // score, is dirt
  int64_t positives_ = 0, negatives_ = 0;
  int64_t intersection_ = 0, union_ = 0, false_positives_ = 0;
};

}  // namespace cleanmap::perception

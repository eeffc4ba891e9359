#include "perception/floor/dirt_eval.h"

#include <algorithm>

#include "common/errors.h"

namespace cleanmap::perception {

void DirtEvaluation::Add(const Image<float, 1>& score, const MaskImage& truth,
                         const MaskImage& decision, const MaskImage& evaluated) {
  const auto same = [&](int w, int h) { return w == score.width && h == score.height; };
  if (!same(truth.width, truth.height) || !same(decision.width, decision.height) ||
      !same(evaluated.width, evaluated.height)) {
    throw InvalidInput("score, truth, decision and evaluated masks must have one size");
  }
  for (size_t k = 0; k < score.data.size(); ++k) {
    if (evaluated.data[k] == 0) continue;
    const bool dirt = truth.data[k] != 0, said = decision.data[k] != 0;
    samples_.emplace_back(score.data[k], dirt);
    (dirt ? positives_ : negatives_)++;
    intersection_ += dirt && said;
    union_ += dirt || said;
    false_positives_ += !dirt && said;
  }
}

double DirtEvaluation::Auc() const {
  if (positives_ == 0 || negatives_ == 0) return 0.0;
  // Mann-Whitney: the probability that a dirt pixel outscores a clean one (ties count half).
  std::vector<std::pair<float, bool>> s = samples_;
  std::sort(s.begin(), s.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  double rank_sum = 0;
  for (size_t i = 0; i < s.size();) {
    size_t j = i;
    while (j < s.size() && s[j].first == s[i].first) ++j;
    const double mid_rank = 0.5 * static_cast<double>(i + 1 + j);
    for (size_t k = i; k < j; ++k) {
      if (s[k].second) rank_sum += mid_rank;
    }
    i = j;
  }
  const double p = static_cast<double>(positives_), n = static_cast<double>(negatives_);
  return (rank_sum - p * (p + 1) / 2) / (p * n);
}

std::vector<RocPoint> DirtEvaluation::Roc(int points) const {
  std::vector<RocPoint> roc;
  if (samples_.empty() || points < 2) return roc;
  std::vector<float> scores;
  for (const auto& [s, d] : samples_) scores.push_back(s);
  std::sort(scores.begin(), scores.end());
  for (int q = points - 1; q >= 0; --q) {
    const float threshold =
        scores[static_cast<size_t>(q) * (scores.size() - 1) / static_cast<size_t>(points - 1)];
    int64_t tp = 0, fp = 0;
    for (const auto& [s, d] : samples_) {
      if (s < threshold) continue;
      (d ? tp : fp)++;
    }
    roc.push_back({threshold,
                   positives_ ? static_cast<double>(tp) / static_cast<double>(positives_) : 0.0,
                   negatives_ ? static_cast<double>(fp) / static_cast<double>(negatives_) : 0.0});
  }
  return roc;
}

double DirtEvaluation::Recall() const {
  return positives_ == 0 ? 0.0
                         : static_cast<double>(intersection_) / static_cast<double>(positives_);
}

double DirtEvaluation::FalsePositiveRate() const {
  return negatives_ == 0 ? 0.0
                         : static_cast<double>(false_positives_) / static_cast<double>(negatives_);
}

double DirtEvaluation::Iou() const {
  return union_ == 0 ? 1.0 : static_cast<double>(intersection_) / static_cast<double>(union_);
}

}  // namespace cleanmap::perception

#include "perception/laser/leg_training.h"

#include <limits>

namespace cleanmap::perception {

void LegTrainingSet::Append(const LegTrainingSet& other) {
  samples.insert(samples.end(), other.samples.begin(), other.samples.end());
  labels.insert(labels.end(), other.labels.begin(), other.labels.end());
}

LegTrainingSet LegSamplesFromPositiveScans(const std::vector<LabelledScan>& scans,
                                           const SegmentationConfig& segmentation,
                                           double match_distance_m) {
  LegTrainingSet set;
  for (const LabelledScan& s : scans) {
    for (const ScanSegment& segment : SegmentScan(s.scan, segmentation)) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& leg : s.legs) nearest = std::min(nearest, (segment.centroid - leg).norm());
      if (nearest > match_distance_m) continue;
      set.samples.push_back(ComputeLegFeatures(segment));
      set.labels.push_back(1);
    }
  }
  return set;
}

LegTrainingSet LegSamplesFromNegativeScans(const std::vector<LabelledScan>& scans,
                                           const SegmentationConfig& segmentation) {
  LegTrainingSet set;
  for (const LabelledScan& s : scans) {
    for (const ScanSegment& segment : SegmentScan(s.scan, segmentation)) {
      set.samples.push_back(ComputeLegFeatures(segment));
      set.labels.push_back(0);
    }
  }
  return set;
}

double LegScore::precision() const {
  const int d = true_positives + false_positives;
  return d ? double(true_positives) / d : 0.0;
}
double LegScore::recall() const {
  const int d = true_positives + false_negatives;
  return d ? double(true_positives) / d : 0.0;
}
double LegScore::f1() const {
  const double p = precision(), r = recall();
  return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
}

LegScore EvaluateLegClassifier(const LegClassifier& classifier, const LegTrainingSet& set,
                               double threshold) {
  LegScore score;
  const std::vector<double> p = classifier.Probabilities(set.samples);
  for (size_t k = 0; k < p.size(); ++k) {
    const bool leg = p[k] >= threshold;
    if (set.labels[k] == 1)
      (leg ? score.true_positives : score.false_negatives)++;
    else
      (leg ? score.false_positives : score.true_negatives)++;
  }
  return score;
}

}  // namespace cleanmap::perception

// Training data for the leg classifier from labelled scans (leg_tracker's positive bags: scans
// with the positions of the legs in them) and scans known to hold no legs (its negative bags):
// a segment whose centroid is within match_distance of a labelled leg is a leg; segments of
// positive scans that match no label are left out (the labels are not exhaustive); every
// segment of a negative scan is a non-leg.
#pragma once

#include <vector>

#include "perception/laser/leg_classifier.h"
#include "perception/laser/scan_csv.h"

namespace cleanmap::perception {

struct LegTrainingSet {
  std::vector<LegFeatures> samples;
  std::vector<int> labels;
  void Append(const LegTrainingSet& other);
};

LegTrainingSet LegSamplesFromPositiveScans(const std::vector<LabelledScan>& scans,
                                           const SegmentationConfig& segmentation,
                                           double match_distance_m = 0.2);
LegTrainingSet LegSamplesFromNegativeScans(const std::vector<LabelledScan>& scans,
                                           const SegmentationConfig& segmentation);

struct LegScore {
  int true_positives = 0, false_positives = 0, false_negatives = 0, true_negatives = 0;
  double precision() const;
  double recall() const;
  double f1() const;
};

LegScore EvaluateLegClassifier(const LegClassifier& classifier, const LegTrainingSet& set,
                               double threshold);

}  // namespace cleanmap::perception

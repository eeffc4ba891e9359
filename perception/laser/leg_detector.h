// People from a planar laser scan at leg height: segments, classified as legs by the forest,
// then paired: two legs closer than max_pair_distance are one person at their midpoint; a lone
// leg confident enough is a person whose other leg is hidden. Positions are in the laser frame.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "perception/laser/laser_scan.h"
#include "perception/laser/leg_classifier.h"
#include "perception/laser/leg_features.h"

namespace cleanmap::perception {

struct LegDetectorConfig {
  std::string model_path = "data/models/legs/leg_forest.yml.gz";  // LegClassifier::Save output
  SegmentationConfig segmentation;
  double leg_threshold = 0.7;          // forest vote fraction for a leg (classes balanced)
  double max_pair_distance_m = 0.6;    // two legs this close belong to one person
  double single_leg_threshold = 0.75;  // a lone leg this sure is still a person
};

struct LegCandidate {
  Eigen::Vector2d position;  // laser frame
  double probability = 0;
};

struct LegPerson {
  Eigen::Vector2d position;  // laser frame
  double probability = 0;
  int legs = 0;
};

class LegDetector {
 public:
  LegDetector(LegClassifier classifier, LegDetectorConfig config);
  // Loads config.model_path (InvalidInput if it is not a leg forest).
  explicit LegDetector(LegDetectorConfig config);

  std::vector<LegCandidate> DetectLegs(const LaserScan& scan) const;
  std::vector<LegPerson> DetectPeople(const LaserScan& scan) const;
  const LegDetectorConfig& config() const { return config_; }

 private:
  LegClassifier classifier_;
  LegDetectorConfig config_;
};

}  // namespace cleanmap::perception

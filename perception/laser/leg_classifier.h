// Leg / not-leg classifier over segment features: a random forest (OpenCV ml::RTrees, as
// leg_tracker uses), the probability being the fraction of trees that vote "leg". OpenCV stays
// in the .cc file.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "perception/laser/leg_features.h"

namespace cleanmap::perception {

struct LegForestConfig {
  int trees = 60;
  int max_depth = 12;
  int min_sample_count = 4;
  bool balance_classes = true;
};

class LegClassifier {
 public:
  // InvalidInput if the file is missing or not a forest with kLegFeatureCount inputs.
  static LegClassifier Load(const std::string& path);
  // labels: 1 leg, 0 not; both classes must be present.
  static LegClassifier Train(const std::vector<LegFeatures>& samples,
                             const std::vector<int>& labels, const LegForestConfig& config);
  void Save(const std::string& path) const;

  std::vector<double> Probabilities(const std::vector<LegFeatures>& samples) const;

  LegClassifier(LegClassifier&&) noexcept;
  LegClassifier& operator=(LegClassifier&&) noexcept;
  ~LegClassifier();

 private:
  struct Forest;
  explicit LegClassifier(std::unique_ptr<Forest> forest);
  std::unique_ptr<Forest> forest_;
};

}  // namespace cleanmap::perception

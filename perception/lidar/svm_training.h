// Training a person classifier the way the shipped models were made: features scaled to [-1, 1]
// (svm-scale), an RBF C-SVC with probability outputs, C and gamma chosen by a k-fold
// cross-validated grid search; writes the libsvm model and its range file.
#pragma once

#include <string>
#include <vector>

namespace cleanmap::perception {

struct LabelledFeatures {
  std::vector<std::vector<double>> features;
  std::vector<int> labels;  // 1 person, -1 not
};

struct SvmTrainingConfig {
  std::vector<double> log2_c = {-1, 1, 3, 5, 7, 9};          // grid of C = 2^v
  std::vector<double> log2_gamma = {-9, -7, -5, -3, -1, 1};  // grid of gamma = 2^v
  int folds = 5;
};

struct SvmTrainingResult {
  double c = 0, gamma = 0;
  double cross_validation_accuracy = 0;  // of the best grid point, 0..1
  int samples = 0, positives = 0;
};

// Reads `label index:value ...` lines (the libsvm format); labels other than 1 count as -1.
LabelledFeatures ReadLibsvmFile(const std::string& path, int feature_count);

// Throws InvalidInput without both classes or with ragged feature vectors.
SvmTrainingResult TrainSvm(const LabelledFeatures& data, const SvmTrainingConfig& config,
                           const std::string& model_path, const std::string& range_path);

}  // namespace cleanmap::perception

// A libsvm model with its svm-scale range file: scales a feature vector as svm-scale does and
// returns the probability that the cluster is a person.
//
// Range file: line 1 `x`, line 2 `lower upper`, then `index min max` per feature. Scaling is
// x' = lower + (upper - lower)(x - min)/(max - min), with x = min -> lower, x = max -> upper, no
// clipping outside [min, max], and features whose min equals max left unscaled. Unlike the
// reference, which read lines by position, the index column is honoured.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace cleanmap::perception {

class SvmClassifier {
 public:
  // Throws InvalidInput for unreadable files, a model without probability estimates or without a
  // `1` (person) label, or a range file whose feature count is not `expected_features`.
  SvmClassifier(const std::string& model_path, const std::string& range_path,
                int expected_features);
  // The same from the two files' contents (libsvm reads only files: they pass through a private
  // temporary folder).
  static std::shared_ptr<SvmClassifier> FromText(const std::string& model_text,
                                                 const std::string& range_text,
                                                 int expected_features);
  ~SvmClassifier();
  SvmClassifier(const SvmClassifier&) = delete;
  SvmClassifier& operator=(const SvmClassifier&) = delete;

  int feature_count() const { return static_cast<int>(min_.size()); }
  std::vector<double> Scale(const std::vector<double>& features) const;
  // Probability of label 1 (person) for unscaled features.
  double PersonProbability(const std::vector<double>& features) const;

  // The model's support vectors in unscaled features, each with its label (1 person, else the
  // other class): the training samples that shaped its boundary, which a model retrained on
  // them and new samples keeps (incremental SVM learning).
  struct SupportVector {
    std::vector<double> features;
    int label = 0;
  };
  std::vector<SupportVector> SupportVectors() const;

 private:
  struct Model;
  std::unique_ptr<Model> model_;
  double lower_ = -1.0, upper_ = 1.0;
  std::vector<double> min_, max_;
};

}  // namespace cleanmap::perception

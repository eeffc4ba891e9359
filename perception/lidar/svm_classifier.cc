#include "perception/lidar/svm_classifier.h"

#include <svm.h>

#include <fstream>
#include <map>
#include <sstream>

#include "common/errors.h"
#include "common/temp_folder.h"

namespace cleanmap::perception {

struct SvmClassifier::Model {
  svm_model* svm = nullptr;
  int person_index = 0;  // position of label 1 in the model's probability estimates
  int max_support_index = 0;
  ~Model() {
    if (svm != nullptr) svm_free_and_destroy_model(&svm);
  }
};

SvmClassifier::SvmClassifier(const std::string& model_path, const std::string& range_path,
                             int expected_features)
    : model_(std::make_unique<Model>()) {
  {
    std::ifstream probe(model_path);
    if (!probe) throw InvalidInput(model_path + ": cannot open the SVM model");
  }
  model_->svm = svm_load_model(model_path.c_str());
  if (model_->svm == nullptr) throw InvalidInput(model_path + ": not a libsvm model");
  if (svm_check_probability_model(model_->svm) == 0) {
    throw InvalidInput(model_path + ": the model has no probability estimates (train with -b 1)");
  }
  std::vector<int> labels(static_cast<size_t>(svm_get_nr_class(model_->svm)));
  svm_get_labels(model_->svm, labels.data());
  model_->person_index = -1;
  for (size_t k = 0; k < labels.size(); ++k) {
    if (labels[k] == 1) model_->person_index = static_cast<int>(k);
  }
  if (model_->person_index < 0) throw InvalidInput(model_path + ": the model has no label 1");
  for (int s = 0; s < model_->svm->l; ++s) {
    for (const svm_node* node = model_->svm->SV[s]; node->index != -1; ++node) {
      model_->max_support_index = std::max(model_->max_support_index, node->index);
    }
  }

  std::ifstream range(range_path);
  if (!range) throw InvalidInput(range_path + ": cannot open the range file");
  std::string line;
  if (!std::getline(range, line) || line.rfind("x", 0) != 0) {
    throw InvalidInput(range_path + ": line 1 must be 'x' (an svm-scale feature range file)");
  }
  if (!std::getline(range, line) || !(std::istringstream(line) >> lower_ >> upper_)) {
    throw InvalidInput(range_path + ": line 2 must be 'lower upper'");
  }
  std::map<int, std::pair<double, double>> ranges;
  int line_number = 2;
  while (std::getline(range, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    int index = 0;
    double lo = 0, hi = 0;
    if (!(std::istringstream(line) >> index >> lo >> hi) || index < 1) {
      throw InvalidInput(range_path + ":" + std::to_string(line_number) +
                         ": expected 'index min max'");
    }
    ranges[index] = {lo, hi};
  }
  const int count = ranges.empty() ? 0 : ranges.rbegin()->first;
  if (count != expected_features) {
    throw InvalidInput(range_path + " describes " + std::to_string(count) +
                       " features, but the chosen feature layout has " +
                       std::to_string(expected_features));
  }
  if (model_->max_support_index > expected_features) {
    throw InvalidInput(model_path + " uses feature " + std::to_string(model_->max_support_index) +
                       ", beyond the layout's " + std::to_string(expected_features));
  }
  min_.assign(static_cast<size_t>(count), 0.0);
  max_.assign(static_cast<size_t>(count), 0.0);
  for (const auto& [index, r] : ranges) {
    min_[static_cast<size_t>(index - 1)] = r.first;
    max_[static_cast<size_t>(index - 1)] = r.second;
  }
}

SvmClassifier::~SvmClassifier() = default;

std::shared_ptr<SvmClassifier> SvmClassifier::FromText(const std::string& model_text,
                                                       const std::string& range_text,
                                                       int expected_features) {
  const TempFolder folder("cleanmap-svm");
  const std::string model_path = folder.File("model"), range_path = folder.File("range");
  std::ofstream(model_path, std::ios::binary) << model_text;
  std::ofstream(range_path, std::ios::binary) << range_text;
  return std::make_shared<SvmClassifier>(model_path, range_path, expected_features);
}

std::vector<double> SvmClassifier::Scale(const std::vector<double>& features) const {
  if (features.size() != min_.size()) {
    throw InvalidInput("expected " + std::to_string(min_.size()) + " features, got " +
                       std::to_string(features.size()));
  }
  std::vector<double> scaled(features);
  for (size_t k = 0; k < scaled.size(); ++k) {
    if (min_[k] == max_[k]) continue;  // single-valued in training: left as it is
    if (scaled[k] == min_[k]) {
      scaled[k] = lower_;
    } else if (scaled[k] == max_[k]) {
      scaled[k] = upper_;
    } else {
      scaled[k] = lower_ + (upper_ - lower_) * (scaled[k] - min_[k]) / (max_[k] - min_[k]);
    }
  }
  return scaled;
}

std::vector<SvmClassifier::SupportVector> SvmClassifier::SupportVectors() const {
  const svm_model* m = model_->svm;
  std::vector<SupportVector> out;
  if (svm_get_nr_class(m) != 2) return out;
  for (int i = 0; i < m->l; ++i) {
    SupportVector sv;
    // Two classes: a positive coefficient is a sample of the first label.
    sv.label = m->sv_coef[0][i] > 0 ? m->label[0] : m->label[1];
    std::vector<double> scaled(min_.size(), 0.0);  // sparse: a missing index is 0
    for (const svm_node* node = m->SV[i]; node->index != -1; ++node) {
      if (node->index >= 1 && node->index <= static_cast<int>(scaled.size())) {
        scaled[static_cast<size_t>(node->index - 1)] = node->value;
      }
    }
    sv.features.resize(scaled.size());
    for (size_t k = 0; k < scaled.size(); ++k) {  // Scale, inverted
      sv.features[k] = min_[k] == max_[k] ? scaled[k]
                                          : min_[k] + (scaled[k] - lower_) * (max_[k] - min_[k]) /
                                                          (upper_ - lower_);
    }
    out.push_back(std::move(sv));
  }
  return out;
}

double SvmClassifier::PersonProbability(const std::vector<double>& features) const {
  const std::vector<double> scaled = Scale(features);
  std::vector<svm_node> nodes(scaled.size() + 1);
  for (size_t k = 0; k < scaled.size(); ++k) {
    nodes[k] = {static_cast<int>(k) + 1, scaled[k]};
  }
  nodes.back() = {-1, 0.0};
  std::vector<double> probabilities(static_cast<size_t>(svm_get_nr_class(model_->svm)));
  svm_predict_probability(model_->svm, nodes.data(), probabilities.data());
  return probabilities[static_cast<size_t>(model_->person_index)];
}

}  // namespace cleanmap::perception

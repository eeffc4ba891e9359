#include "perception/lidar/svm_training.h"

#include <svm.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

// libsvm prints progress to stdout; a library stays quiet.
void Quiet(const char*) {}

struct Problem {
  std::vector<std::vector<svm_node>> rows;
  std::vector<svm_node*> pointers;
  std::vector<double> labels;
  svm_problem problem{};
};

}  // namespace

LabelledFeatures ReadLibsvmFile(const std::string& path, int feature_count) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(path + ": cannot open file");
  LabelledFeatures data;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    double label = 0;
    if (!(fields >> label))
      throw InvalidInput(path + ":" + std::to_string(line_number) + ": no label");
    std::vector<double> x(static_cast<size_t>(feature_count), 0.0);
    std::string pair;
    while (fields >> pair) {
      const size_t colon = pair.find(':');
      int index = 0;
      double value = 0;
      try {
        index = std::stoi(pair.substr(0, colon));
        value = std::stod(pair.substr(colon + 1));
      } catch (const std::exception&) {
        index = 0;  // reported below
      }
      if (colon == std::string::npos || index < 1 || index > feature_count ||
          !std::isfinite(value)) {
        throw InvalidInput(
            path + ":" + std::to_string(line_number) + ": '" + pair +
            "' is not index:value with 1 <= index <= " + std::to_string(feature_count));
      }
      x[static_cast<size_t>(index - 1)] = value;
    }
    data.features.push_back(std::move(x));
    data.labels.push_back(label == 1 ? 1 : -1);
  }
  return data;
}

namespace {

void CheckTrainingData(const LabelledFeatures& data, const SvmTrainingConfig& config,
                       SvmTrainingResult* result) {
  const size_t n = data.features.size();
  if (n == 0 || n != data.labels.size()) throw InvalidInput("no labelled samples to train on");
  const size_t d = data.features[0].size();
  result->samples = static_cast<int>(n);
  for (size_t k = 0; k < n; ++k) {
    if (data.features[k].size() != d) throw InvalidInput("samples have different feature counts");
    result->positives += data.labels[k] == 1;
  }
  if (result->positives == 0 || result->positives == static_cast<int>(n)) {
    throw InvalidInput("training needs both person and non-person samples");
  }
  if (static_cast<int>(n) < config.folds) throw InvalidInput("fewer samples than folds");
}

// svm-scale: per feature min and max over the training set, onto [-1, 1].
void ScaleIntoProblem(const LabelledFeatures& data, std::vector<double>* lo,
                      std::vector<double>* hi, Problem* p) {
  const size_t n = data.features.size(), d = data.features[0].size();
  lo->assign(d, std::numeric_limits<double>::max());
  hi->assign(d, std::numeric_limits<double>::lowest());
  for (const auto& x : data.features) {
    for (size_t j = 0; j < d; ++j) {
      (*lo)[j] = std::min((*lo)[j], x[j]);
      (*hi)[j] = std::max((*hi)[j], x[j]);
    }
  }
  p->rows.resize(n);
  for (size_t k = 0; k < n; ++k) {
    for (size_t j = 0; j < d; ++j) {
      double v = data.features[k][j];
      if ((*lo)[j] != (*hi)[j]) v = -1.0 + 2.0 * (v - (*lo)[j]) / ((*hi)[j] - (*lo)[j]);
      p->rows[k].push_back({static_cast<int>(j) + 1, v});
    }
    p->rows[k].push_back({-1, 0.0});
    p->pointers.push_back(p->rows[k].data());
    p->labels.push_back(data.labels[k]);
  }
  p->problem.l = static_cast<int>(n);
  p->problem.y = p->labels.data();
  p->problem.x = p->pointers.data();
}

// Cross-validated accuracy over the (C, gamma) grid; the best point goes to result.
void GridSearch(Problem& p, const SvmTrainingConfig& config, svm_parameter param,
                SvmTrainingResult* result) {
  const size_t n = p.labels.size();
  std::vector<double> predicted(n);
  double best = -1;
  for (double lc : config.log2_c) {
    for (double lg : config.log2_gamma) {
      param.C = std::pow(2.0, lc);
      param.gamma = std::pow(2.0, lg);
      param.probability = 0;
      if (const char* error = svm_check_parameter(&p.problem, &param)) {
        throw InvalidInput(std::string("libsvm: ") + error);
      }
      svm_cross_validation(&p.problem, &param, config.folds, predicted.data());
      int correct = 0;
      for (size_t k = 0; k < n; ++k) correct += predicted[k] == p.labels[k];
      const double accuracy = static_cast<double>(correct) / static_cast<double>(n);
      // Among equally accurate points the least regularised (largest C) wins: on separable data
      // every point of the grid is "accurate", and the smallest C gives flat probabilities.
      if (accuracy > best || (accuracy == best && param.C > result->c)) {
        best = accuracy;
        result->c = param.C;
        result->gamma = param.gamma;
      }
    }
  }
  result->cross_validation_accuracy = best;
}

void WriteRange(const std::string& path, const std::vector<double>& lo,
                const std::vector<double>& hi) {
  std::ofstream range(path);
  range.precision(17);
  range << "x\n-1 1\n";
  for (size_t j = 0; j < lo.size(); ++j) range << j + 1 << " " << lo[j] << " " << hi[j] << "\n";
  if (!range) throw InvalidInput(path + ": cannot write the range file");
}

}  // namespace

SvmTrainingResult TrainSvm(const LabelledFeatures& data, const SvmTrainingConfig& config,
                           const std::string& model_path, const std::string& range_path) {
  SvmTrainingResult result;
  CheckTrainingData(data, config, &result);
  std::vector<double> lo, hi;
  Problem p;
  ScaleIntoProblem(data, &lo, &hi, &p);
  svm_set_print_string_function(Quiet);
  svm_parameter param{};
  param.svm_type = C_SVC;
  param.kernel_type = RBF;
  param.cache_size = 100;
  param.eps = 1e-3;
  param.shrinking = 1;
  GridSearch(p, config, param, &result);
  param.C = result.c;
  param.gamma = result.gamma;
  param.probability = 1;
  svm_model* model = svm_train(&p.problem, &param);
  const int saved = svm_save_model(model_path.c_str(), model);
  svm_free_and_destroy_model(&model);
  if (saved != 0) throw InvalidInput(model_path + ": cannot write the model");
  WriteRange(range_path, lo, hi);
  return result;
}

}  // namespace cleanmap::perception

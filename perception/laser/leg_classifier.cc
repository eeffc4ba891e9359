#include "perception/laser/leg_classifier.h"

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "common/errors.h"

namespace cleanmap::perception {

struct LegClassifier::Forest {
  cv::Ptr<cv::ml::RTrees> trees;
};

LegClassifier::LegClassifier(std::unique_ptr<Forest> forest) : forest_(std::move(forest)) {}
LegClassifier::LegClassifier(LegClassifier&&) noexcept = default;
LegClassifier& LegClassifier::operator=(LegClassifier&&) noexcept = default;
LegClassifier::~LegClassifier() = default;

namespace {

cv::Mat ToMat(const std::vector<LegFeatures>& samples) {
  cv::Mat m(static_cast<int>(samples.size()), kLegFeatureCount, CV_32F);
  for (size_t r = 0; r < samples.size(); ++r) {
    for (int c = 0; c < kLegFeatureCount; ++c) {
      m.at<float>(static_cast<int>(r), c) = samples[r][static_cast<size_t>(c)];
    }
  }
  return m;
}

}  // namespace

LegClassifier LegClassifier::Load(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InvalidInput(path + ": no leg classifier file");
  }
  cv::Ptr<cv::ml::RTrees> trees;
  try {
    trees = cv::ml::RTrees::load(path);
  } catch (const cv::Exception& e) {
    throw InvalidInput(path + ": not a leg classifier (" + e.msg + ")");
  }
  if (trees.empty() || !trees->isTrained() || !trees->isClassifier() ||
      trees->getVarCount() != kLegFeatureCount) {
    throw InvalidInput(path + ": not a leg classifier with " + std::to_string(kLegFeatureCount) +
                       " features");
  }
  return LegClassifier(std::make_unique<Forest>(Forest{trees}));
}

LegClassifier LegClassifier::Train(const std::vector<LegFeatures>& samples,
                                   const std::vector<int>& labels, const LegForestConfig& config) {
  if (samples.size() != labels.size() || samples.empty()) {
    throw InvalidInput("leg training needs one label per sample");
  }
  bool has[2] = {false, false};
  for (int l : labels) {
    if (l != 0 && l != 1) throw InvalidInput("leg labels are 0 or 1");
    has[l] = true;
  }
  if (!has[0] || !has[1]) throw InvalidInput("leg training needs legs and non-legs");
  double legs = 0;
  for (int l : labels) legs += l;
  cv::Mat responses(static_cast<int>(labels.size()), 1, CV_32S);
  for (size_t k = 0; k < labels.size(); ++k) responses.at<int>(static_cast<int>(k)) = labels[k];
  auto trees = cv::ml::RTrees::create();
  trees->setMaxDepth(config.max_depth);
  trees->setMinSampleCount(config.min_sample_count);
  trees->setCalculateVarImportance(false);
  trees->setActiveVarCount(0);  // sqrt(features) per split
  if (config.balance_classes) {
    // Scans hold many more non-legs than legs: weigh the classes equally.
    const double others = static_cast<double>(labels.size()) - legs;
    trees->setPriors(cv::Mat_<float>({1, 2}, {1.0f, static_cast<float>(others / legs)}));
  }
  trees->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, config.trees, 0));
  // A fixed seed: the same data gives the same forest.
  cv::theRNG().state = 0x2545F4914F6CDD1DULL;
  trees->train(cv::ml::TrainData::create(ToMat(samples), cv::ml::ROW_SAMPLE, responses));
  return LegClassifier(std::make_unique<Forest>(Forest{trees}));
}

void LegClassifier::Save(const std::string& path) const { forest_->trees->save(path); }

std::vector<double> LegClassifier::Probabilities(const std::vector<LegFeatures>& samples) const {
  std::vector<double> p(samples.size(), 0.0);
  if (samples.empty()) return p;
  cv::Mat votes;
  forest_->trees->getVotes(ToMat(samples), votes, 0);
  // Row 0 holds the class labels; row r + 1 the votes of sample r per class.
  int leg_column = -1;
  for (int c = 0; c < votes.cols; ++c) {
    if (votes.at<int>(0, c) == 1) leg_column = c;
  }
  if (leg_column < 0) return p;
  for (size_t r = 0; r < samples.size(); ++r) {
    double total = 0;
    for (int c = 0; c < votes.cols; ++c) total += votes.at<int>(static_cast<int>(r) + 1, c);
    if (total > 0) p[r] = votes.at<int>(static_cast<int>(r) + 1, leg_column) / total;
  }
  return p;
}

}  // namespace cleanmap::perception

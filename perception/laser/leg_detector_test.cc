#include "perception/laser/leg_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>

#include "common/errors.h"
#include "perception/laser/leg_training.h"

namespace cleanmap::perception {
namespace {

const std::string kData = "../shared/data/laser2d/leg_tracker/";

// A scan of circles (legs) and a straight wall, ray cast like a 2D laser with 3 mm range noise.
LaserScan RenderScan(const std::vector<Eigen::Vector3d>& circles, double wall_x) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.003);
  LaserScan scan;
  scan.angle_min = -M_PI / 2;
  scan.angle_increment = 0.0061359;
  scan.range_min = 0.02;
  scan.range_max = 11;
  for (int k = 0; k < 512; ++k) {
    const double a = scan.angle_min + k * scan.angle_increment;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double best = d.x() > 1e-6 ? wall_x / d.x() : std::numeric_limits<double>::infinity();
    for (const auto& c : circles) {
      const Eigen::Vector2d o = -c.head<2>();
      const double b = o.dot(d), q = o.squaredNorm() - c.z() * c.z();
      const double disc = b * b - q;
      if (disc >= 0 && -b - std::sqrt(disc) > 0) best = std::min(best, -b - std::sqrt(disc));
    }
    scan.ranges.push_back(static_cast<float>(best + noise(rng)));
  }
  return scan;
}

class LegDetectorTest : public ::testing::Test {
 protected:
  // Leave one positive bag out: train on the other four and three quarters of the negative bag
  // (blocks of 20 scans, fold k holds out every fourth block starting at k % 4).
  static void SetUpTestSuite() {
    const SegmentationConfig seg;
    positives_ = new std::vector<LegTrainingSet>;
    for (const char* name :
         {"positive_1", "positive_2", "positive_3", "positive_4", "positive_6"}) {
      positives_->push_back(
          LegSamplesFromPositiveScans(ReadScanCsvFile(kData + name + "_extracted.csv", true), seg));
    }
    negative_blocks_ = new std::vector<LegTrainingSet>(4);
    const auto negative = ReadScanCsvFile(kData + "negative_2_right_scan.csv", false);
    for (size_t k = 0; k < negative.size(); ++k) {
      (*negative_blocks_)[(k / 20) % 4].Append(LegSamplesFromNegativeScans({negative[k]}, seg));
    }
  }
  static void TearDownTestSuite() {
    delete positives_;
    delete negative_blocks_;
  }
  static void Fold(size_t hold, LegTrainingSet* train, LegTrainingSet* test) {
    for (size_t k = 0; k < positives_->size(); ++k) {
      (k == hold ? test : train)->Append((*positives_)[k]);
    }
    for (size_t k = 0; k < 4; ++k) (k == hold % 4 ? test : train)->Append((*negative_blocks_)[k]);
  }
  static std::vector<LegTrainingSet>* positives_;
  static std::vector<LegTrainingSet>* negative_blocks_;
};
std::vector<LegTrainingSet>* LegDetectorTest::positives_ = nullptr;
std::vector<LegTrainingSet>* LegDetectorTest::negative_blocks_ = nullptr;

TEST_F(LegDetectorTest, ForestSeparatesHeldOutLegsFromClutter) {
  // Real scans: leg_tracker's labelled legs against the clutter of an empty hall seen from a
  // moving platform (chair and table legs, door frames): single segments are ambiguous, which is
  // why people are made of leg pairs and tracked over time.
  LegScore total;
  double f1_sum = 0;
  for (size_t hold = 0; hold < positives_->size(); ++hold) {
    LegTrainingSet train, test;
    Fold(hold, &train, &test);
    const LegClassifier classifier = LegClassifier::Train(train.samples, train.labels, {});
    const LegScore score =
        EvaluateLegClassifier(classifier, test, LegDetectorConfig{}.leg_threshold);
    std::cout << "fold " << hold << ": precision " << score.precision() << " recall "
              << score.recall() << " F1 " << score.f1() << "\n";
    f1_sum += score.f1();
    total.true_positives += score.true_positives;
    total.false_positives += score.false_positives;
    total.false_negatives += score.false_negatives;
  }
  const double mean_f1 = f1_sum / static_cast<double>(positives_->size());
  std::cout << "leg forest, leave one bag out: mean F1 " << mean_f1 << ", pooled precision "
            << total.precision() << " recall " << total.recall() << "\n";
  EXPECT_GT(total.true_positives + total.false_negatives, 1000);
  EXPECT_GT(mean_f1, 0.45);  // measured 0.53
  EXPECT_GT(total.recall(), 0.6);
}

TEST_F(LegDetectorTest, PairsLegsIntoPeopleInARenderedScan) {
  LegTrainingSet train, test;
  Fold(0, &train, &test);
  LegDetector detector(LegClassifier::Train(train.samples, train.labels, {}), {});
  // Two people: legs 0.25 m apart at 2 m and 3.5 m; a wall at 6 m.
  const LaserScan scan = RenderScan(
      {{2.0, 0.5, 0.085}, {2.05, 0.8, 0.085}, {3.5, -1.0, 0.085}, {3.4, -1.26, 0.085}}, 6.0);
  const auto people = detector.DetectPeople(scan);
  ASSERT_EQ(people.size(), 2u);
  std::vector<Eigen::Vector2d> truth = {{2.025, 0.65}, {3.45, -1.13}};
  for (const auto& t : truth) {
    double nearest = 1e9;
    int legs = 0;
    for (const auto& p : people) {
      if ((p.position - t).norm() < nearest) {
        nearest = (p.position - t).norm();
        legs = p.legs;
      }
    }
    EXPECT_LT(nearest, 0.1);
    EXPECT_EQ(legs, 2);
  }
  // The wall alone is nobody.
  EXPECT_TRUE(detector.DetectPeople(RenderScan({}, 4.0)).empty());
}

TEST_F(LegDetectorTest, SavesAndLoadsTheSameForest) {
  LegTrainingSet train, test;
  Fold(1, &train, &test);
  const LegClassifier classifier = LegClassifier::Train(train.samples, train.labels, {});
  const auto path = std::filesystem::temp_directory_path() / "cleanmap_leg_forest_test.yml";
  classifier.Save(path.string());
  const LegClassifier loaded = LegClassifier::Load(path.string());
  EXPECT_EQ(loaded.Probabilities(test.samples), classifier.Probabilities(test.samples));
  std::filesystem::remove(path);
  EXPECT_THROW(LegClassifier::Load(path.string()), InvalidInput);
  EXPECT_THROW(LegClassifier::Load(kData + "negative_2_right_scan.csv"), InvalidInput);
}

TEST(LegTrainingTest, RejectsOneClassTraining) {
  std::vector<LegFeatures> samples(3);
  EXPECT_THROW(LegClassifier::Train(samples, {1, 1, 1}, {}), InvalidInput);
  EXPECT_THROW(LegClassifier::Train(samples, {1, 0}, {}), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::perception

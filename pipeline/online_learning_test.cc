#include "pipeline/online_learning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/errors.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::pipeline {
namespace {

constexpr int kFeatures = 4;

// People's clusters have features around (1, 1, 0, 0), objects' around (-1, -1, 0, 0).
std::vector<double> Features(bool person, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 0.5);
  const double m = person ? 1.0 : -1.0;
  return {m + n(rng), m + n(rng), n(rng), n(rng)};
}

class FakeSink : public ModelSink {
 public:
  std::shared_ptr<const perception::SvmClassifier> ActiveClassifier() override {
    if (!active) throw std::runtime_error("no model");
    return active;
  }
  void Publish(const TrainedModel& model) override {
    published.push_back(model);
    if (model.activate) {
      active = perception::SvmClassifier::FromText(model.model_text, model.range_text, kFeatures);
    }
  }
  std::shared_ptr<const perception::SvmClassifier> active;
  std::vector<TrainedModel> published;
};

// Four people walking at 0.6 m/s and four objects standing, seen at 5 Hz for `seconds`.
void Stream(OnlineLearner& learner, double seconds, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> jitter(0.0, 0.03);
  for (int k = 0; k < seconds * 5; ++k) {
    const double t = 1000.0 + 0.2 * k;
    std::vector<LearningCandidate> frame;
    for (int p = 0; p < 4; ++p) {
      // Back and forth along a 12 m aisle of its own.
      const double along = std::fmod(0.6 * (t - 1000.0), 24.0);
      const double x = along < 12 ? along : 24 - along;
      frame.push_back({Features(true, rng), x + jitter(rng), 5.0 * p + jitter(rng)});
    }
    for (int o = 0; o < 4; ++o) {
      frame.push_back({Features(false, rng), -5.0 + jitter(rng), 5.0 * o + 2.5 + jitter(rng)});
    }
    learner.AddFrame("m", t, frame);
  }
}

OnlineLearningConfig Enabled() {
  OnlineLearningConfig c;
  c.enabled = true;
  return c;
}

perception::LabelledFeatures Clean(int n, unsigned seed) {
  std::mt19937 rng(seed);
  perception::LabelledFeatures d;
  for (int k = 0; k < n; ++k) {
    d.features.push_back(Features(k % 2 == 0, rng));
    d.labels.push_back(k % 2 == 0 ? 1 : -1);
  }
  return d;
}

// A model trained on well-labelled samples (files in `dir`).
std::shared_ptr<const perception::SvmClassifier> TrainedOnCleanSamples(testing::TempDir& dir) {
  perception::TrainSvm(Clean(200, 4), {}, dir.File("good.model"), dir.File("good.range"));
  return std::make_shared<perception::SvmClassifier>(dir.File("good.model"), dir.File("good.range"),
                                                     kFeatures);
}

TEST(OnlineLearnerTest, RoundsCollectTheirQuotaRetrainAndStopAfterMaxRounds) {
  FakeSink sink;
  OnlineLearner learner(Enabled(), kFeatures, sink);
  Stream(learner, 200.0);
  learner.WaitIdle();
  const LearningStatus status = learner.Status();
  ASSERT_EQ(sink.published.size(), 3u) << status.last_error;
  EXPECT_EQ(status.rounds_done, 3);
  EXPECT_TRUE(status.last_error.empty());
  for (size_t r = 0; r < 3; ++r) {
    const TrainedModel& m = sink.published[r];
    EXPECT_EQ(m.round, static_cast<int>(r) + 1);
    // Training is cumulative: round r has at least r * (20 + 20) samples.
    EXPECT_GE(m.train_samples, 40 * m.round);
    EXPECT_GE(m.train_positives, 20 * m.round);
    EXPECT_GT(m.holdout_samples, 0);
    // Activated when not worse on the held-back samples than the active model (the first has
    // nothing to beat); with 26-39 held back, one slip in either model decides it.
    EXPECT_EQ(m.activate, r == 0 || m.holdout_f1 >= m.active_holdout_f1);
    EXPECT_GT(m.holdout_f1, 0.9);
  }
  // Walking clusters are people and standing ones objects, with no label given by hand.
  EXPECT_GT(F1(*sink.active, Clean(400, 9), 0.7), 0.95);
  // After the last round, frames are no longer collected.
  Stream(learner, 20.0, 2);
  EXPECT_EQ(learner.Status().train_samples, status.train_samples);
}

// Shoppers who stand at a shelf for 20 s between walks: their standing pieces look like objects
// but they are people, and must not become negatives.
TEST(OnlineLearnerTest, PeopleWhoPauseAreNotTakenForObjects) {
  auto negatives_from_pausing_people = [](double static_min_duration_s) {
    FakeSink sink;
    OnlineLearningConfig c = Enabled();
    c.static_min_duration_s = static_min_duration_s;
    OnlineLearner learner(c, kFeatures, sink);
    std::mt19937 rng(3);
    std::normal_distribution<double> jitter(0.0, 0.03);
    double x = 0.0;
    for (int k = 0; k < 5 * 120; ++k) {
      const double t = 1000.0 + 0.2 * k;
      const bool walking = std::fmod(t - 1000.0, 40.0) >= 20.0;  // 20 s still, 20 s walking
      if (walking) x += 0.6 * 0.2;
      std::vector<LearningCandidate> frame;
      for (int p = 0; p < 4; ++p) {
        frame.push_back({Features(true, rng), x + jitter(rng), 5.0 * p + jitter(rng)});
      }
      learner.AddFrame("m", t, frame);
    }
    learner.EndMission("m");
    return learner.Status().round_negatives;
  };
  EXPECT_GT(negatives_from_pausing_people(0.0), 0);  // the reference's rule: 10 s pieces
  EXPECT_EQ(negatives_from_pausing_people(30.0), 0);
}

TEST(OnlineLearnerTest, AWorseModelIsStoredButNotActivated) {
  FakeSink sink;
  // The active model was trained well; the learner's grid is deliberately useless (a tiny C and
  // a huge gamma), so its models score worse on the held-back samples.
  testing::TempDir dir("online_learning");
  sink.active = TrainedOnCleanSamples(dir);
  const auto good = sink.active;
  ASSERT_GT(F1(*good, Clean(400, 9), 0.7), 0.95);
  OnlineLearningConfig c = Enabled();
  c.max_rounds = 1;
  c.svm = {{-12}, {10}, 2};
  OnlineLearner learner(c, kFeatures, sink);
  Stream(learner, 80.0);
  learner.WaitIdle();
  ASSERT_EQ(sink.published.size(), 1u) << learner.Status().last_error;
  const TrainedModel& m = sink.published[0];
  EXPECT_LT(m.holdout_f1, m.active_holdout_f1);
  EXPECT_FALSE(m.activate);
  EXPECT_EQ(sink.active, good);
}

// With keep_support_vectors, a round trains on the active model's support vectors too.
TEST(OnlineLearnerTest, KeptSupportVectorsJoinTheSitesSamples) {
  FakeSink sink;
  testing::TempDir dir("online_learning_sv");
  sink.active = TrainedOnCleanSamples(dir);
  const size_t support_vectors = sink.active->SupportVectors().size();
  ASSERT_GT(support_vectors, 0u);
  OnlineLearningConfig c = Enabled();
  c.max_rounds = 1;
  c.keep_support_vectors = true;
  OnlineLearner learner(c, kFeatures, sink);
  Stream(learner, 80.0);
  learner.WaitIdle();
  ASSERT_EQ(sink.published.size(), 1u) << learner.Status().last_error;
  const TrainedModel& m = sink.published[0];
  EXPECT_EQ(m.support_vectors_kept, static_cast<int>(support_vectors));
  EXPECT_EQ(m.train_samples, learner.Status().train_samples + m.support_vectors_kept);
  EXPECT_GT(F1(*sink.active, Clean(400, 9), 0.7), 0.95);
}

TEST(OnlineLearnerTest, DisabledLearnsNothingAndBadInputIsRefused) {
  FakeSink sink;
  OnlineLearner off({}, kFeatures, sink);
  Stream(off, 60.0);
  EXPECT_EQ(off.Status().train_samples, 0);
  EXPECT_TRUE(sink.published.empty());
  OnlineLearner on(Enabled(), kFeatures, sink);
  EXPECT_THROW(on.AddFrame("m", 1.0, {{{1.0, 2.0}, 0, 0}}), InvalidInput);
  OnlineLearningConfig bad = Enabled();
  bad.holdout_every = 1;
  EXPECT_THROW(OnlineLearner(bad, kFeatures, sink), InvalidInput);
  bad = Enabled();
  bad.labels.human_min_speed = 5;
  EXPECT_THROW(OnlineLearner(bad, kFeatures, sink), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::pipeline

// Online learning of the lidar person classifier, the FLOBOT framework: every candidate cluster
// the detector sees is tracked; trajectories that walked like a person make their clusters
// positive samples, trajectories that stood still like an object make theirs negative; once a
// round has its quota (20 + 20 by default) the SVM is retrained on all samples so far, for a
// bounded number of rounds. A new model is compared with the active one on held-back samples and
// activated only if it is not worse. Training runs on a worker thread: ingest never waits.
#pragma once

#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "perception/lidar/svm_classifier.h"
#include "perception/lidar/svm_training.h"
#include "perception/tracking/people_tracker.h"
#include "perception/tracking/trajectory_labels.h"

namespace cleanmap::pipeline {

struct OnlineLearningConfig {
  bool enabled = false;
  int positives_per_round = 20;
  int negatives_per_round = 20;
  int max_rounds = 3;              // then the model stays as it is
  int keep_models = 5;             // stored versions kept (the active one always)
  int samples_per_trajectory = 5;  // spread over a trajectory, so one walk cannot fill a round
  int holdout_every = 4;           // every 4th labelled sample is held back for validation
  double segment_s = 10.0;         // long-lived tracks are labelled in pieces this long
  // A static piece becomes negatives only once its track has stood still this long in all; a
  // track that moves before is a person who paused, and its pieces are dropped. Shoppers stand
  // at shelves for ten seconds and more: on a simulated supermarket half the negatives of
  // 10 s pieces were people (0 labels every static piece, as the reference did).
  double static_min_duration_s = 30.0;
  size_t max_pending_samples = 20000;  // clusters waiting for their trajectory's label
  double threshold = 0.7;              // P(person) that counts as a person when scoring models
  // Each round also trains on the active model's support vectors, so that the site's samples
  // adapt the model (the shipped one first, trained on many real people) instead of replacing it
  // with one learnt from a few dozen clusters. Off by default, as in the reference: on a
  // simulated supermarket it did not lift the held-back frame F1 above the shipped model's
  // (bench/online_learning_accuracy.sh), as the trajectory labels are noisier than that model.
  bool keep_support_vectors = false;
  double cluster_noise_m = 0.1;  // the cluster tracker's detection noise
  // m/s^2: lower than for tracking people, so that a standing object's estimate stays put
  double cluster_acceleration_noise = 0.5;
  perception::TrajectoryLabelConfig labels;
  perception::SvmTrainingConfig svm = {{1, 3, 5, 7}, {-7, -5, -3, -1}, 4};
};

void ValidateOnlineLearningConfig(const OnlineLearningConfig& config);

// One cluster of one frame: its features, its centroid in the map frame.
struct LearningCandidate {
  std::vector<double> features;
  double x = 0, y = 0;
};

// What a round produced.
struct TrainedModel {
  int round = 0;  // 1-based
  std::string model_text, range_text;
  int train_samples = 0, train_positives = 0, holdout_samples = 0;
  int support_vectors_kept = 0;  // of train_samples, from the active model
  double holdout_f1 = 0;         // of this model
  double active_holdout_f1 = 0;  // of the model that was active, on the same samples
  double cross_validation_accuracy = 0, c = 0, gamma = 0;
  bool activate = false;  // holdout_f1 >= active_holdout_f1
};

// Where models go and where the active one comes from (the server: the map store and the lidar
// detector; tests: a fake).
class ModelSink {
 public:
  virtual ~ModelSink() = default;
  virtual std::shared_ptr<const perception::SvmClassifier> ActiveClassifier() = 0;
  virtual void Publish(const TrainedModel& model) = 0;  // stores it; activates it if asked
};

struct LearningStatus {
  bool enabled = false;
  int rounds_done = 0, max_rounds = 0;
  int round_positives = 0, round_negatives = 0;  // collected towards the next round
  int train_samples = 0, holdout_samples = 0;
  bool training = false;
  std::string last_error;
  std::vector<TrainedModel> rounds;  // without the model texts
};

double F1(const perception::SvmClassifier& classifier, const perception::LabelledFeatures& data,
          double threshold);

class OnlineLearner {
 public:
  // Throws InvalidInput for an invalid config.
  OnlineLearner(const OnlineLearningConfig& config, int feature_count, ModelSink& sink);
  ~OnlineLearner();  // waits for a running training round

  // One lidar frame of a mission: every candidate cluster (after the volume filter).
  void AddFrame(const std::string& mission_id, double t,
                const std::vector<LearningCandidate>& candidates);
  // Labels what the mission's tracks still hold and forgets the mission.
  void EndMission(const std::string& mission_id);

  LearningStatus Status();
  void WaitIdle();  // until no round is training

 private:
  struct Sample {
    std::vector<double> features;
  };
  // Static pieces of one live track, waiting for static_min_duration_s of standing still.
  struct StandingTrack {
    double since = 0.0;           // the first static piece's start
    std::vector<Sample> samples;  // spread over its pieces, samples_per_trajectory each
    bool confirmed = false;       // stood long enough: its pieces are negatives at once
  };
  // `whole`: finished trajectories, not pieces of live ones.
  void Label(const std::string& mission_id, const std::vector<perception::FinishedTrack>& pieces,
             bool whole);
  // The pending samples of a trajectory, at most samples_per_trajectory spread evenly.
  std::vector<Sample> TakeSamples(const perception::FinishedTrack& trajectory);
  void AddLabelled(std::vector<Sample> samples, bool person);
  // A static piece: held until its track has stood long enough; nothing while held.
  std::vector<Sample> HoldStatic(const std::string& mission_id,
                                 const perception::FinishedTrack& piece, bool whole);
  void MaybeStartRound();  // with mutex_ held
  void Train(perception::LabelledFeatures train, perception::LabelledFeatures holdout, int round);

  OnlineLearningConfig config_;
  int feature_count_;
  ModelSink& sink_;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<perception::PeopleTracker>> trackers_;
  std::map<int64_t, Sample> pending_;                              // by tag
  std::map<std::pair<std::string, int>, StandingTrack> standing_;  // by mission and track id
  int64_t next_tag_ = 0;
  int64_t labelled_ = 0;  // samples labelled so far (every holdout_every-th is held back)
  perception::LabelledFeatures train_, holdout_;
  int round_positives_ = 0, round_negatives_ = 0;
  int rounds_started_ = 0;
  std::future<void> training_;
  std::vector<TrainedModel> rounds_;
  std::string last_error_;
};

}  // namespace cleanmap::pipeline

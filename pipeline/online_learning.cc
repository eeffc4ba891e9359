#include "pipeline/online_learning.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "common/temp_folder.h"

namespace cleanmap::pipeline {
namespace {

std::string ReadWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

perception::TrackerConfig ClusterTrackerConfig(const OnlineLearningConfig& c) {
  perception::TrackerConfig t;
  perception::DetectorModel clusters{"clusters"};
  clusters.noise_std = {c.cluster_noise_m, c.cluster_noise_m};
  clusters.seq_size = 3;
  clusters.seq_time = 1.0;
  t.detectors = {clusters};
  t.motion.acceleration_noise = c.cluster_acceleration_noise;
  return t;
}

}  // namespace

void ValidateOnlineLearningConfig(const OnlineLearningConfig& c) {
  if (c.positives_per_round < 1 || c.negatives_per_round < 1) {
    throw InvalidInput("online_learning needs at least one positive and one negative per round");
  }
  if (c.max_rounds < 0 || c.max_rounds > 1000) {
    throw InvalidInput("online_learning.max_rounds must be 0..1000");
  }
  if (c.keep_models < 1) throw InvalidInput("online_learning.keep_models must be >= 1");
  if (c.samples_per_trajectory < 1) {
    throw InvalidInput("online_learning.samples_per_trajectory must be >= 1");
  }
  if (c.holdout_every < 2) throw InvalidInput("online_learning.holdout_every must be >= 2");
  if (!(c.segment_s > 0) || !std::isfinite(c.segment_s)) {
    throw InvalidInput("online_learning.segment_s must be > 0");
  }
  if (!(c.static_min_duration_s >= 0) || !std::isfinite(c.static_min_duration_s)) {
    throw InvalidInput("online_learning.static_min_duration_s must be >= 0");
  }
  if (c.max_pending_samples < 1) {
    throw InvalidInput("online_learning.max_pending_samples must be >= 1");
  }
  if (!(c.threshold >= 0 && c.threshold <= 1)) {
    throw InvalidInput("online_learning.threshold must be within [0, 1]");
  }
  if (!(c.cluster_noise_m > 0)) throw InvalidInput("online_learning.cluster_noise_m must be > 0");
  if (c.svm.log2_c.empty() || c.svm.log2_gamma.empty() || c.svm.folds < 2) {
    throw InvalidInput("online_learning svm grid needs values and >= 2 folds");
  }
  perception::ValidateTrajectoryLabelConfig(c.labels);
}

double F1(const perception::SvmClassifier& classifier, const perception::LabelledFeatures& data,
          double threshold) {
  int tp = 0, fp = 0, fn = 0;
  for (size_t k = 0; k < data.features.size(); ++k) {
    const bool predicted = classifier.PersonProbability(data.features[k]) >= threshold;
    const bool person = data.labels[k] == 1;
    tp += predicted && person;
    fp += predicted && !person;
    fn += !predicted && person;
  }
  return tp + fp + fn == 0 ? 1.0 : 2.0 * tp / (2.0 * tp + fp + fn);
}

OnlineLearner::OnlineLearner(const OnlineLearningConfig& config, int feature_count, ModelSink& sink)
    : config_(config), feature_count_(feature_count), sink_(sink) {
  ValidateOnlineLearningConfig(config);
  if (feature_count < 1) throw InvalidInput("online learning needs a feature layout");
}

OnlineLearner::~OnlineLearner() { WaitIdle(); }

void OnlineLearner::WaitIdle() {
  for (;;) {
    std::future<void> running;
    {
      std::lock_guard lock(mutex_);
      // A round that filled up while the previous one trained starts now.
      if (!training_.valid()) MaybeStartRound();
      if (!training_.valid()) return;
      running = std::move(training_);
    }
    running.wait();
  }
}

void OnlineLearner::AddFrame(const std::string& mission_id, double t,
                             const std::vector<LearningCandidate>& candidates) {
  if (!config_.enabled) return;
  std::lock_guard lock(mutex_);
  if (rounds_started_ >= config_.max_rounds) return;
  auto& tracker = trackers_[mission_id];
  if (!tracker)
    tracker = std::make_unique<perception::PeopleTracker>(ClusterTrackerConfig(config_));
  std::vector<Eigen::Vector2d> z;
  std::vector<int64_t> tags;
  for (const auto& c : candidates) {
    if (static_cast<int>(c.features.size()) != feature_count_) {
      throw InvalidInput("a learning candidate has " + std::to_string(c.features.size()) +
                         " features, the layout " + std::to_string(feature_count_));
    }
    z.emplace_back(c.x, c.y);
    tags.push_back(next_tag_);
    pending_.emplace(next_tag_++, Sample{c.features});
  }
  while (pending_.size() > config_.max_pending_samples) pending_.erase(pending_.begin());
  tracker->Process("clusters", t, z, Eigen::Vector3d::Zero(), tags);
  Label(mission_id, tracker->TakeFinished(), true);
  Label(mission_id, tracker->TakeHistory(config_.segment_s), false);
  MaybeStartRound();
}

void OnlineLearner::EndMission(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  const auto it = trackers_.find(mission_id);
  if (it == trackers_.end()) return;
  Label(mission_id, it->second->TakeFinished(true), true);
  trackers_.erase(it);
  for (auto s = standing_.begin(); s != standing_.end();) {
    s = s->first.first == mission_id ? standing_.erase(s) : std::next(s);
  }
  MaybeStartRound();
}

void OnlineLearner::Label(const std::string& mission_id,
                          const std::vector<perception::FinishedTrack>& pieces, bool whole) {
  for (const auto& piece : pieces) {
    const auto label = perception::LabelTrajectory(piece.points, config_.labels);
    if (label == perception::TrajectoryLabel::kStatic) {
      AddLabelled(HoldStatic(mission_id, piece, whole), false);
      continue;
    }
    standing_.erase({mission_id, piece.id});  // it moved (or ended): a person who paused
    if (label == perception::TrajectoryLabel::kHuman) AddLabelled(TakeSamples(piece), true);
  }
}

std::vector<OnlineLearner::Sample> OnlineLearner::TakeSamples(
    const perception::FinishedTrack& trajectory) {
  std::vector<int64_t> tags;
  for (const auto& p : trajectory.points) {
    if (p.tag >= 0 && pending_.count(p.tag)) tags.push_back(p.tag);
  }
  const size_t take = std::min(tags.size(), static_cast<size_t>(config_.samples_per_trajectory));
  std::vector<Sample> samples;
  for (size_t k = 0; k < take; ++k) {
    auto node = pending_.extract(tags[k * tags.size() / take]);
    if (!node.empty()) samples.push_back(std::move(node.mapped()));
  }
  return samples;
}

std::vector<OnlineLearner::Sample> OnlineLearner::HoldStatic(const std::string& mission_id,
                                                             const perception::FinishedTrack& piece,
                                                             bool whole) {
  if (piece.points.empty()) return {};
  const auto key = std::pair{mission_id, piece.id};
  auto [it, fresh] = standing_.try_emplace(key);
  StandingTrack& track = it->second;
  if (fresh) track.since = piece.points.front().t;
  std::vector<Sample> samples = TakeSamples(piece);
  if (!track.confirmed) {
    track.confirmed = piece.points.back().t - track.since >= config_.static_min_duration_s;
  }
  if (!track.confirmed) {
    for (Sample& s : samples) track.samples.push_back(std::move(s));
    if (whole) standing_.erase(it);  // ended before it had stood long enough
    return {};
  }
  for (Sample& s : track.samples) samples.push_back(std::move(s));
  track.samples.clear();
  if (whole) standing_.erase(it);
  return samples;
}

void OnlineLearner::AddLabelled(std::vector<Sample> samples, bool person) {
  int& collected = person ? round_positives_ : round_negatives_;
  const int quota = person ? config_.positives_per_round : config_.negatives_per_round;
  for (Sample& sample : samples) {
    if (collected >= quota) break;
    const bool held_back = ++labelled_ % config_.holdout_every == 0;
    auto& set = held_back ? holdout_ : train_;
    set.features.push_back(std::move(sample.features));
    set.labels.push_back(person ? 1 : -1);
    if (!held_back) ++collected;
  }
}

void OnlineLearner::MaybeStartRound() {
  if (rounds_started_ >= config_.max_rounds) return;
  if (round_positives_ < config_.positives_per_round ||
      round_negatives_ < config_.negatives_per_round) {
    return;
  }
  if (training_.valid() &&
      training_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
    return;  // the previous round is still training; this one starts on a later frame
  }
  round_positives_ = round_negatives_ = 0;
  const int round = ++rounds_started_;
  training_ = std::async(std::launch::async, &OnlineLearner::Train, this, train_, holdout_, round);
}

void OnlineLearner::Train(perception::LabelledFeatures train, perception::LabelledFeatures holdout,
                          int round) {
  TrainedModel model;
  model.round = round;
  try {
    std::shared_ptr<const perception::SvmClassifier> active;
    try {
      active = sink_.ActiveClassifier();
    } catch (const std::exception&) {
      active = nullptr;  // no usable active model: anything is better, nothing to keep
    }
    if (active && config_.keep_support_vectors && active->feature_count() == feature_count_) {
      for (auto& sv : active->SupportVectors()) {
        train.features.push_back(std::move(sv.features));
        train.labels.push_back(sv.label == 1 ? 1 : -1);
        ++model.support_vectors_kept;
      }
    }
    const TempFolder folder("cleanmap-learn");
    const auto result =
        perception::TrainSvm(train, config_.svm, folder.File("model"), folder.File("range"));
    model.model_text = ReadWhole(folder.File("model"));
    model.range_text = ReadWhole(folder.File("range"));
    const perception::SvmClassifier candidate(folder.File("model"), folder.File("range"),
                                              feature_count_);
    model.train_samples = result.samples;
    model.train_positives = result.positives;
    model.holdout_samples = static_cast<int>(holdout.features.size());
    model.cross_validation_accuracy = result.cross_validation_accuracy;
    model.c = result.c;
    model.gamma = result.gamma;
    model.holdout_f1 = F1(candidate, holdout, config_.threshold);
    model.active_holdout_f1 = active ? F1(*active, holdout, config_.threshold) : 0.0;
    model.activate = model.holdout_f1 >= model.active_holdout_f1;
    sink_.Publish(model);
    model.model_text.clear();
    model.range_text.clear();
    std::lock_guard lock(mutex_);
    rounds_.push_back(model);
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    last_error_ = "round " + std::to_string(round) + ": " + e.what();
  }
}

LearningStatus OnlineLearner::Status() {
  std::lock_guard lock(mutex_);
  LearningStatus s;
  s.enabled = config_.enabled;
  s.rounds_done = static_cast<int>(rounds_.size());
  s.max_rounds = config_.max_rounds;
  s.round_positives = round_positives_;
  s.round_negatives = round_negatives_;
  s.train_samples = static_cast<int>(train_.features.size());
  s.holdout_samples = static_cast<int>(holdout_.features.size());
  s.training =
      training_.valid() && training_.wait_for(std::chrono::seconds(0)) != std::future_status::ready;
  s.last_error = last_error_;
  s.rounds = rounds_;
  return s;
}

}  // namespace cleanmap::pipeline

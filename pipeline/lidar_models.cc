#include "pipeline/lidar_models.h"

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "perception/lidar/cluster_features.h"

namespace cleanmap::pipeline {

LidarModels::LidarModels(mapstore::MapStore& store, const perception::HumanDetectorConfig& config,
                         int keep_models)
    : store_(store), config_(config), keep_models_(keep_models) {}

std::shared_ptr<const perception::HumanDetector> LidarModels::Load(int64_t version) {
  try {
    if (version == 0) return std::make_shared<const perception::HumanDetector>(config_);
    const auto record = store_.FindModel(kLidarModelKind, version);
    if (!record)
      throw NotFound(
          "no " + std::string(kLidarModelKind) + " model version " + std::to_string(version),
          "model-not-found");
    return std::make_shared<const perception::HumanDetector>(
        config_, perception::SvmClassifier::FromText(record->model, record->range,
                                                     perception::FeatureCount(config_.layout)));
  } catch (const NotFound&) {
    throw;
  } catch (const std::exception& e) {
    throw ModelUnavailable(std::string("the lidar human detector could not load: ") + e.what(),
                           "detector-unavailable");
  }
}

std::shared_ptr<const perception::HumanDetector> LidarModels::Detector() {
  std::lock_guard lock(mutex_);
  if (!loaded_) {
    const auto active = store_.ActiveModel(kLidarModelKind);
    active_version_ = active ? active->version : 0;
    detector_ = Load(active_version_);
    loaded_ = true;
  }
  return detector_;
}

int64_t LidarModels::active_version() {
  std::lock_guard lock(mutex_);
  if (!loaded_) {
    const auto active = store_.ActiveModel(kLidarModelKind);
    return active ? active->version : 0;
  }
  return active_version_;
}

void LidarModels::Activate(int64_t version) {
  auto detector = Load(version);  // before touching the store: a broken model is not activated
  std::lock_guard lock(mutex_);
  if (version == 0) {
    store_.DeactivateModels(kLidarModelKind);
  } else {
    store_.ActivateModel(kLidarModelKind, version);
  }
  detector_ = std::move(detector);
  active_version_ = version;
  loaded_ = true;
}

std::shared_ptr<const perception::SvmClassifier> LidarModels::ActiveClassifier() {
  const auto detector = Detector();
  // The classifier lives as long as the detector that owns it.
  return std::shared_ptr<const perception::SvmClassifier>(detector, &detector->classifier());
}

void LidarModels::Publish(const TrainedModel& m) {
  const nlohmann::json metadata = {{"source", "online-learning"},
                                   {"round", m.round},
                                   {"layout", perception::ToString(config_.layout)},
                                   {"train_samples", m.train_samples},
                                   {"train_positives", m.train_positives},
                                   {"support_vectors_kept", m.support_vectors_kept},
                                   {"holdout_samples", m.holdout_samples},
                                   {"holdout_f1", m.holdout_f1},
                                   {"previous_holdout_f1", m.active_holdout_f1},
                                   {"cross_validation_accuracy", m.cross_validation_accuracy},
                                   {"c", m.c},
                                   {"gamma", m.gamma},
                                   {"accepted", m.activate}};
  const int64_t version =
      store_.AddModel({kLidarModelKind, 0, 0, m.model_text, m.range_text, metadata.dump(), false});
  if (m.activate) Activate(version);
  store_.PruneModels(kLidarModelKind, keep_models_);
}

}  // namespace cleanmap::pipeline

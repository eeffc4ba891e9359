// The lidar person detector the server runs, and the classifier versions behind it: the model
// shipped in data/ (version 0) or a version trained online and stored in the map store. Swapping
// the active detector is one pointer exchange under a lock; requests that hold the old one finish
// with it.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "common/errors.h"
#include "mapstore/map_store.h"
#include "perception/lidar/human_detector.h"
#include "pipeline/online_learning.h"

namespace cleanmap::pipeline {

inline constexpr const char* kLidarModelKind = "lidar-person";

class LidarModels : public ModelSink {
 public:
  // Nothing is loaded until first use, so a server without model files serves everything else.
  LidarModels(mapstore::MapStore& store, const perception::HumanDetectorConfig& config,
              int keep_models = 5);

  // The active detector; throws ModelUnavailable when it cannot be loaded.
  std::shared_ptr<const perception::HumanDetector> Detector();
  // Version 0 is the shipped model. NotFound for a version that is not stored.
  void Activate(int64_t version);
  // A detector with one version's classifier, active or not (e.g. to score it); the store is
  // not changed. NotFound for a version that is not stored.
  std::shared_ptr<const perception::HumanDetector> Version(int64_t version) {
    return Load(version);
  }
  int64_t active_version();

  std::shared_ptr<const perception::SvmClassifier> ActiveClassifier() override;
  void Publish(const TrainedModel& model) override;

 private:
  std::shared_ptr<const perception::HumanDetector> Load(int64_t version);

  mapstore::MapStore& store_;
  perception::HumanDetectorConfig config_;
  int keep_models_;
  std::mutex mutex_;
  bool loaded_ = false;
  int64_t active_version_ = 0;
  std::shared_ptr<const perception::HumanDetector> detector_;
};

}  // namespace cleanmap::pipeline

// The FLOBOT 3D-lidar human detector: z pass-through, ring clustering, the human-size volume
// filter, cluster features and the SVM. Pure computation on one cloud in the sensor frame.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "perception/lidar/cluster_features.h"
#include "perception/lidar/lidar_types.h"
#include "perception/lidar/ring_clustering.h"
#include "perception/lidar/svm_classifier.h"

namespace cleanmap::perception {

struct VolumeFilterConfig {
  bool enabled = true;
  float min_width = 0.2f, max_width = 1.0f;  // x and y extents of the box, metres
  float min_height = 0.5f, max_height = 2.0f;
};

struct HumanDetectorConfig {
  RingClusteringConfig clustering;
  VolumeFilterConfig volume;
  FeatureLayout layout = FeatureLayout::kFlobot71;
  std::string model_path = "data/models/flobot/pedestrian.model";
  std::string range_path = "data/models/flobot/pedestrian.range";
  double threshold = 0.7;  // a candidate is a person when P(person) >= threshold
};

struct HumanCandidate {
  ClusterIndices points;
  Box3 box;
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  std::vector<double> features;
  double probability = 0.0;
  bool is_person = false;
};

bool PassesVolumeFilter(const Box3& box, const VolumeFilterConfig& config);

class HumanDetector {
 public:
  // Loads the model; throws InvalidInput (unreadable files, feature count not the layout's).
  explicit HumanDetector(const HumanDetectorConfig& config);
  // With a classifier loaded elsewhere (e.g. a model trained online); config's paths unused.
  HumanDetector(const HumanDetectorConfig& config, std::shared_ptr<const SvmClassifier> classifier);

  // Every cluster that passed the volume filter, classified.
  std::vector<HumanCandidate> Candidates(const LidarCloud& cloud) const;
  // Only the people.
  std::vector<HumanCandidate> Detect(const LidarCloud& cloud) const;

  const HumanDetectorConfig& config() const { return config_; }
  const SvmClassifier& classifier() const { return *classifier_; }

 private:
  HumanDetectorConfig config_;
  std::shared_ptr<const SvmClassifier> classifier_;
};

}  // namespace cleanmap::perception

#include "perception/lidar/human_detector.h"

#include "common/errors.h"

namespace cleanmap::perception {

bool PassesVolumeFilter(const Box3& box, const VolumeFilterConfig& c) {
  if (!c.enabled) return true;
  const Eigen::Vector3f size = box.size();
  return size.x() >= c.min_width && size.x() <= c.max_width && size.y() >= c.min_width &&
         size.y() <= c.max_width && size.z() >= c.min_height && size.z() <= c.max_height;
}

HumanDetector::HumanDetector(const HumanDetectorConfig& config)
    : config_(config),
      classifier_(std::make_shared<SvmClassifier>(config.model_path, config.range_path,
                                                  FeatureCount(config.layout))) {
  if (!(config.threshold >= 0.0 && config.threshold <= 1.0)) {
    throw InvalidInput("the person probability threshold must be within [0, 1]");
  }
}

HumanDetector::HumanDetector(const HumanDetectorConfig& config,
                             std::shared_ptr<const SvmClassifier> classifier)
    : config_(config), classifier_(std::move(classifier)) {
  if (!classifier_) throw InvalidInput("no classifier");
  if (classifier_->feature_count() != FeatureCount(config.layout)) {
    throw InvalidInput("the classifier expects " + std::to_string(classifier_->feature_count()) +
                       " features; the layout has " + std::to_string(FeatureCount(config.layout)));
  }
  if (!(config.threshold >= 0.0 && config.threshold <= 1.0)) {
    throw InvalidInput("the person probability threshold must be within [0, 1]");
  }
}

std::vector<HumanCandidate> HumanDetector::Candidates(const LidarCloud& cloud) const {
  std::vector<HumanCandidate> candidates;
  for (ClusterIndices& cluster : ClusterInRings(cloud, config_.clustering)) {
    HumanCandidate c;
    c.box = BoundingBox(cloud, cluster);
    if (!PassesVolumeFilter(c.box, config_.volume)) continue;
    c.centroid = Centroid(cloud, cluster);
    c.features = ComputeClusterFeatures(cloud, cluster, config_.layout);
    c.probability = classifier_->PersonProbability(c.features);
    c.is_person = c.probability >= config_.threshold;
    c.points = std::move(cluster);
    candidates.push_back(std::move(c));
  }
  return candidates;
}

std::vector<HumanCandidate> HumanDetector::Detect(const LidarCloud& cloud) const {
  std::vector<HumanCandidate> people;
  for (HumanCandidate& c : Candidates(cloud)) {
    if (c.is_person) people.push_back(std::move(c));
  }
  return people;
}

}  // namespace cleanmap::perception

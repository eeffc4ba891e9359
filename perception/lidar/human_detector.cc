#include "perception/lidar/human_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "common/errors.h"

namespace cleanmap::perception {

namespace {

// The cluster's horizontal extents along its principal axes (of the xy covariance): (major,
// minor).
std::pair<float, float> PrincipalExtents(const LidarCloud& cloud, const ClusterIndices& cluster) {
  double mx = 0, my = 0;
  for (int k : cluster)
    mx += cloud[static_cast<size_t>(k)].x, my += cloud[static_cast<size_t>(k)].y;
  mx /= static_cast<double>(cluster.size()), my /= static_cast<double>(cluster.size());
  double sxx = 0, syy = 0, sxy = 0;
  for (int k : cluster) {
    const double dx = cloud[static_cast<size_t>(k)].x - mx,
                 dy = cloud[static_cast<size_t>(k)].y - my;
    sxx += dx * dx, syy += dy * dy, sxy += dx * dy;
  }
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  const double c = std::cos(angle), s = std::sin(angle);
  double a0 = std::numeric_limits<double>::infinity(), a1 = -a0, b0 = a0, b1 = -a0;
  for (int k : cluster) {
    const double x = cloud[static_cast<size_t>(k)].x - mx, y = cloud[static_cast<size_t>(k)].y - my;
    const double along = c * x + s * y, across = -s * x + c * y;
    a0 = std::min(a0, along), a1 = std::max(a1, along);
    b0 = std::min(b0, across), b1 = std::max(b1, across);
  }
  return {static_cast<float>(a1 - a0), static_cast<float>(b1 - b0)};
}

}  // namespace

bool PassesVolumeFilter(const LidarCloud& cloud, const ClusterIndices& cluster, const Box3& box,
                        const VolumeFilterConfig& c) {
  if (!c.enabled) return true;
  const Eigen::Vector3f size = box.size();
  if (!(size.z() >= c.min_height && size.z() <= c.max_height)) return false;
  if (c.frame == VolumeFrame::kSensorAxes) {
    return size.x() >= c.min_width && size.x() <= c.max_width && size.y() >= c.min_width &&
           size.y() <= c.max_width;
  }
  if (cluster.empty()) return false;
  const auto [major, minor] = PrincipalExtents(cloud, cluster);
  return major >= c.min_width && major <= c.max_width && minor >= c.min_thickness;
}

namespace {

// Too wide for a person, not too wide to be a person glued to something.
bool WorthSplitting(const Box3& box, const VolumeFilterConfig& c) {
  const Eigen::Vector3f size = box.size();
  const float across = std::hypot(size.x(), size.y());
  return across > c.max_width && across <= c.max_split_width;
}

// The pieces of `cluster` whose ground projections are apart by more than the tolerance.
std::vector<ClusterIndices> SplitFromAbove(const LidarCloud& cloud, const ClusterIndices& cluster,
                                           const HumanDetectorConfig& config) {
  LidarCloud flat(cluster.size());
  for (size_t k = 0; k < cluster.size(); ++k) {
    const LidarPoint& p = cloud[static_cast<size_t>(cluster[k])];
    flat[k] = {p.x, p.y, 0.0f, p.intensity};
  }
  ClusterIndices all(cluster.size());
  std::iota(all.begin(), all.end(), 0);
  std::vector<ClusterIndices> pieces =
      EuclideanClusters(flat, all, config.volume.split_tolerance,
                        config.clustering.min_cluster_points, config.clustering.max_cluster_points);
  for (ClusterIndices& piece : pieces) {
    for (int& k : piece) k = cluster[static_cast<size_t>(k)];
  }
  return pieces;
}

}  // namespace

std::vector<ClusterIndices> VolumeFilteredClusters(const LidarCloud& cloud, float sensor_height,
                                                   const HumanDetectorConfig& config) {
  const ClusterIndices above = PointsAboveGround(cloud, sensor_height, config.clustering.z_min,
                                                 config.clustering.z_max, config.ground);
  std::vector<ClusterIndices> kept;
  for (ClusterIndices& cluster : ClusterInRings(cloud, above, config.clustering)) {
    const Box3 box = BoundingBox(cloud, cluster);
    if (PassesVolumeFilter(cloud, cluster, box, config.volume)) {
      kept.push_back(std::move(cluster));
    } else if (config.volume.enabled && config.volume.split_tolerance > 0 &&
               WorthSplitting(box, config.volume)) {
      for (ClusterIndices& piece : SplitFromAbove(cloud, cluster, config)) {
        if (PassesVolumeFilter(cloud, piece, BoundingBox(cloud, piece), config.volume)) {
          kept.push_back(std::move(piece));
        }
      }
    }
  }
  return kept;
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
  return Candidates(cloud, config_.ground.sensor_height);
}

std::vector<HumanCandidate> HumanDetector::Candidates(const LidarCloud& cloud,
                                                      float sensor_height) const {
  std::vector<HumanCandidate> candidates;
  for (ClusterIndices& cluster : VolumeFilteredClusters(cloud, sensor_height, config_)) {
    HumanCandidate c;
    c.box = BoundingBox(cloud, cluster);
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
  return Detect(cloud, config_.ground.sensor_height);
}

std::vector<HumanCandidate> HumanDetector::Detect(const LidarCloud& cloud,
                                                  float sensor_height) const {
  std::vector<HumanCandidate> people;
  for (HumanCandidate& c : Candidates(cloud, sensor_height)) {
    if (c.is_person) people.push_back(std::move(c));
  }
  return people;
}

}  // namespace cleanmap::perception

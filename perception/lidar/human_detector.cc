#include "perception/lidar/human_detector.h"

#include <Eigen/Eigenvalues>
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

float Across(const Box3& box) { return std::hypot(box.size().x(), box.size().y()); }

// Too wide for a person, not too wide to be a person glued to something (or wider, if pieces
// standing in front of the rest are looked for).
bool WorthSplitting(const Box3& box, const VolumeFilterConfig& c) {
  const float across = Across(box);
  return across > c.max_width && (across <= c.max_split_width || c.min_standoff > 0);
}

float Bearing(const LidarPoint& p) { return std::atan2(p.y, p.x); }

float WrappedAngle(float a) { return std::remainder(a, 2.0f * static_cast<float>(M_PI)); }

// Whether `piece` of `cluster` stands in front of the rest, by at least `standoff`: the
// farthest of the cluster's other points within a few degrees of bearing on each side of the
// piece (what lies behind it, seen past its edges) make a line, and the piece's centroid is that
// much nearer the sensor than the line where the sight line to it crosses it. With points on one
// side only (a shelf's end), the farthest of them is the measure, which a wall seen at a glancing
// angle can pass: the classifier and the structure filter are left to reject such pieces.
bool StandsInFront(const LidarCloud& cloud, const ClusterIndices& cluster,
                   const ClusterIndices& piece, float standoff) {
  constexpr float kBeside = 0.06f;  // rad, about 3.4 degrees
  const Eigen::Vector2f c = Centroid(cloud, piece).head<2>();
  const float centre = std::atan2(c.y(), c.x());
  float left = 0.0f, right = 0.0f;  // the piece's bearing span around its centre
  for (int k : piece) {
    const float d = WrappedAngle(Bearing(cloud[static_cast<size_t>(k)]) - centre);
    left = std::min(left, d), right = std::max(right, d);
  }
  ClusterIndices sorted_piece = piece;
  std::sort(sorted_piece.begin(), sorted_piece.end());
  const LidarPoint* behind[2] = {nullptr, nullptr};  // beyond the left and the right edge
  const auto range = [](const LidarPoint* p) { return std::hypot(p->x, p->y); };
  for (int k : cluster) {
    if (std::binary_search(sorted_piece.begin(), sorted_piece.end(), k)) continue;
    const LidarPoint& q = cloud[static_cast<size_t>(k)];
    const float d = WrappedAngle(Bearing(q) - centre);
    const int side =
        d < left && d >= left - kBeside ? 0 : (d > right && d <= right + kBeside ? 1 : -1);
    if (side >= 0 && (!behind[side] || range(&q) > range(behind[side]))) behind[side] = &q;
  }
  if (!behind[0] && !behind[1]) return false;
  const float at = c.norm();
  if (!behind[0] || !behind[1]) return range(behind[0] ? behind[0] : behind[1]) - at >= standoff;
  // Where the sight line to c crosses the line from one behind point to the other.
  const Eigen::Vector2f a(behind[0]->x, behind[0]->y), b(behind[1]->x, behind[1]->y);
  const Eigen::Vector2f u = c / at, ab = b - a;
  const float denominator = u.x() * ab.y() - u.y() * ab.x();
  if (std::abs(denominator) < 1e-6f) return false;
  const float crossing = (a.x() * ab.y() - a.y() * ab.x()) / denominator;
  return crossing - at >= standoff;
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

Eigen::Vector2f HorizontalCentre(const LidarCloud& cloud, const ClusterIndices& indices) {
  return Centroid(cloud, indices).head<2>();
}

// The two centres of `group` cut in two along its principal horizontal axis where the halves'
// spreads along it add up to the least, if they are min_body_separation apart and each half is
// narrow enough for one person (see VolumeFilterConfig::min_body_separation).
bool AddTwoBodyCentres(const LidarCloud& cloud, const ClusterIndices& group,
                       const VolumeFilterConfig& config, std::vector<Eigen::Vector2f>* centres) {
  constexpr size_t kMinHalf = 3;  // returns on each side
  if (config.min_body_separation <= 0 || group.size() < 2 * kMinHalf) return false;
  const Eigen::Vector2f mean = HorizontalCentre(cloud, group);
  Eigen::Matrix2f covariance = Eigen::Matrix2f::Zero();
  std::vector<Eigen::Vector2f> flat;
  flat.reserve(group.size());
  for (int k : group) {
    const LidarPoint& p = cloud[static_cast<size_t>(k)];
    flat.emplace_back(p.x - mean.x(), p.y - mean.y());
    covariance += flat.back() * flat.back().transpose();
  }
  const Eigen::Vector2f axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2f>(covariance)
                                   .eigenvectors()
                                   .col(1);  // the largest eigenvalue's
  std::sort(flat.begin(), flat.end(), [&](const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
    return a.dot(axis) < b.dot(axis);
  });
  // Prefix sums of the projections and their squares give each cut's two spreads in O(1).
  const size_t n = flat.size();
  std::vector<double> sum(n + 1, 0.0), squares(n + 1, 0.0);
  for (size_t k = 0; k < n; ++k) {
    const double v = flat[k].dot(axis);
    sum[k + 1] = sum[k] + v, squares[k + 1] = squares[k] + v * v;
  }
  const auto spread = [&](size_t from, size_t to) {  // sum of squared deviations in [from, to)
    const double s = sum[to] - sum[from], m = static_cast<double>(to - from);
    return squares[to] - squares[from] - s * s / m;
  };
  size_t cut = kMinHalf;
  for (size_t k = kMinHalf + 1; k + kMinHalf <= n; ++k) {
    if (spread(0, k) + spread(k, n) < spread(0, cut) + spread(cut, n)) cut = k;
  }
  const auto half = [&](size_t from, size_t to, Eigen::Vector2f* centre) {
    Eigen::Vector2f lo = flat[from], hi = flat[from], total = Eigen::Vector2f::Zero();
    for (size_t k = from; k < to; ++k) {
      lo = lo.cwiseMin(flat[k]), hi = hi.cwiseMax(flat[k]), total += flat[k];
    }
    *centre = mean + total / static_cast<float>(to - from);
    return (hi - lo).norm() <= 0.8f * config.max_width;
  };
  Eigen::Vector2f a, b;
  if (!half(0, cut, &a) || !half(cut, n, &b) || (a - b).norm() < config.min_body_separation) {
    return false;
  }
  centres->push_back(a);
  centres->push_back(b);
  return true;
}

// The centres of the upper bodies among `points`, those at least `height` above the floor; a
// group too wide for one person is looked at again higher up (upper_body_highest), and cut in
// two if that does not part it and `two_bodies` (min_body_separation).
void AddUpperBodyCentres(const LidarCloud& cloud, const ClusterIndices& points, float height,
                         const FloorPlane& floor, const HumanDetectorConfig& config,
                         bool two_bodies, std::vector<Eigen::Vector2f>* centres) {
  constexpr float kStep = 0.15f;
  ClusterIndices high;
  for (int k : points) {
    if (floor.HeightOf(cloud[static_cast<size_t>(k)]) >= height) high.push_back(k);
  }
  const bool first_look = height == config.volume.upper_body_height;
  for (const ClusterIndices& upper : SplitFromAbove(cloud, high, config)) {
    const Eigen::Vector3f size = BoundingBox(cloud, upper).size();
    const float across = std::hypot(size.x(), size.y());
    if (across <= 0.8f * config.volume.max_width) {
      // Higher up, a head has height; a ring's line across a wall has none.
      if (first_look || size.z() >= 0.1f) centres->push_back(HorizontalCentre(cloud, upper));
    } else if (across <= 2.0f * config.volume.max_width) {  // two people, not a wall
      std::vector<Eigen::Vector2f> heads;
      if (height + kStep <= config.volume.upper_body_highest) {
        AddUpperBodyCentres(cloud, upper, height + kStep, floor, config, two_bodies, &heads);
      }
      // Only two or more apart are people side by side.
      if (heads.size() >= 2) {
        centres->insert(centres->end(), heads.begin(), heads.end());
      } else if (two_bodies && size.z() >= 0.1f) {  // bodies, not a ring's line across a wall
        AddTwoBodyCentres(cloud, upper, config.volume, centres);
      }
    }
  }
}

// The people cut out of `piece` around its upper bodies (see upper_body_height); two bodies
// under one head are looked for only in a piece of a cluster narrow enough to be people, not
// structure, where a stretch of wall between two shadows would be cut in two as well.
std::vector<ClusterIndices> SplitByUpperBodies(const LidarCloud& cloud, const ClusterIndices& piece,
                                               const FloorPlane& floor,
                                               const HumanDetectorConfig& config, bool structure) {
  const VolumeFilterConfig& v = config.volume;
  std::vector<Eigen::Vector2f> centres;
  AddUpperBodyCentres(cloud, piece, v.upper_body_height, floor, config, !structure, &centres);
  std::vector<ClusterIndices> people(centres.size());
  const float r2 = v.upper_body_radius * v.upper_body_radius;
  for (int k : piece) {
    const Eigen::Vector2f p(cloud[static_cast<size_t>(k)].x, cloud[static_cast<size_t>(k)].y);
    size_t nearest = centres.size();
    float best = r2;
    for (size_t c = 0; c < centres.size(); ++c) {
      const float d2 = (p - centres[c]).squaredNorm();
      if (d2 <= best) best = d2, nearest = c;
    }
    if (nearest < centres.size()) people[nearest].push_back(k);
  }
  return people;
}

// The pieces of a cluster too wide for one person that pass the filter: split from above, and
// what is still too wide cut around its upper bodies.
void KeepPeopleOfWideCluster(const LidarCloud& cloud, const ClusterIndices& cluster,
                             const FloorPlane& floor, const HumanDetectorConfig& config,
                             std::vector<ClusterIndices>& kept) {
  const VolumeFilterConfig& v = config.volume;
  // Beyond max_split_width the cluster is mostly structure: only what stands in front counts.
  const bool structure = Across(BoundingBox(cloud, cluster)) > v.max_split_width;
  const auto in_front = [&](const ClusterIndices& person) {
    return !structure || StandsInFront(cloud, cluster, person, v.min_standoff);
  };
  for (ClusterIndices& piece : SplitFromAbove(cloud, cluster, config)) {
    const Box3 box = BoundingBox(cloud, piece);
    if (PassesVolumeFilter(cloud, piece, box, v)) {
      if (in_front(piece)) kept.push_back(std::move(piece));
      continue;
    }
    const Eigen::Vector3f size = box.size();
    if (v.upper_body_height <= 0 || std::hypot(size.x(), size.y()) <= v.max_width) continue;
    for (ClusterIndices& person : SplitByUpperBodies(cloud, piece, floor, config, structure)) {
      if (static_cast<int>(person.size()) >= config.clustering.min_cluster_points &&
          PassesVolumeFilter(cloud, person, BoundingBox(cloud, person), v) && in_front(person)) {
        kept.push_back(std::move(person));
      }
    }
  }
}

std::vector<ClusterIndices> VolumeFilteredClusters(const LidarCloud& cloud, const FloorPlane& floor,
                                                   const HumanDetectorConfig& config) {
  const ClusterIndices above = PointsAboveGround(cloud, floor, config.clustering.z_min,
                                                 config.clustering.z_max, config.ground);
  std::vector<ClusterIndices> kept;
  for (ClusterIndices& cluster : ClusterInRings(cloud, above, config.clustering)) {
    const Box3 box = BoundingBox(cloud, cluster);
    if (PassesVolumeFilter(cloud, cluster, box, config.volume)) {
      kept.push_back(std::move(cluster));
    } else if (config.volume.enabled && config.volume.split_tolerance > 0 &&
               WorthSplitting(box, config.volume)) {
      KeepPeopleOfWideCluster(cloud, cluster, floor, config, kept);
    }
  }
  return kept;
}

float Median(std::vector<float>& v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

std::vector<ClusterIndices> VolumeFilteredClusters(const LidarCloud& cloud, float sensor_height,
                                                   const HumanDetectorConfig& config) {
  return VolumeFilteredClusters(cloud, EstimateFloor(cloud, sensor_height, config.ground), config);
}

Appearance AppearanceOf(const LidarCloud& cloud, const ClusterIndices& cluster,
                        const FloorPlane& floor, float sensor_height, const AppearanceConfig& c) {
  std::vector<float> legs, torso;
  float top = -std::numeric_limits<float>::infinity();
  for (int k : cluster) {
    const LidarPoint& p = cloud[static_cast<size_t>(k)];
    const float h = floor.HeightOf(p);
    top = std::max(top, h);
    if (h >= c.legs_from && h <= c.legs_to) legs.push_back(p.intensity);
    if (h >= c.torso_from && h <= c.torso_to) torso.push_back(p.intensity);
  }
  Appearance a;
  const auto min_points = static_cast<size_t>(std::max(1, c.min_band_points));
  if (legs.size() >= min_points) a.legs_reflectivity = Median(legs);
  if (torso.size() >= min_points) a.torso_reflectivity = Median(torso);
  if (!cluster.empty()) {
    const Eigen::Vector3f centre = Centroid(cloud, cluster);
    const float range = std::hypot(centre.x(), centre.y());
    const float highest_beam =
        sensor_height + range * std::tan(c.max_elevation_deg * static_cast<float>(M_PI) / 180.0f);
    if (top < highest_beam - c.top_margin) a.height = top;
  }
  return a;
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
  const FloorPlane floor = EstimateFloor(cloud, sensor_height, config_.ground);
  for (ClusterIndices& cluster : VolumeFilteredClusters(cloud, floor, config_)) {
    HumanCandidate c;
    c.box = BoundingBox(cloud, cluster);
    c.centroid = Centroid(cloud, cluster);
    c.features = ComputeClusterFeatures(cloud, cluster, config_.layout);
    c.probability = classifier_->PersonProbability(c.features);
    c.is_person = c.probability >= config_.threshold;
    if (c.is_person) {
      c.appearance = AppearanceOf(cloud, cluster, floor, sensor_height, config_.appearance);
    }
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

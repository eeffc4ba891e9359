#include "perception/rgbd/leg_detector.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "perception/rgbd/voxel_clusters.h"

namespace cleanmap::perception {
namespace {

// In range: finite, and no farther than max_range (which also keeps grid cells from overflowing).
bool Usable(const ColouredPoint& p, double max_range) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
         p.x * p.x + p.y * p.y + p.z * p.z <= max_range * max_range;
}

// About sample_points of the usable points that may be floor, evenly spread: RANSAC's cost is
// iterations times points, and it needs a floor that is a good share of its points to draw three
// of it often (the floor, well below the camera, is most of what is there). Nothing else of a
// 640x480 frame is copied.
std::vector<Eigen::Vector3f> FloorSample(std::span<const ColouredPoint> points,
                                         const RgbdLegConfig& config) {
  const auto may_be_floor = [&](const ColouredPoint& p) {
    return Usable(p, config.max_range) && MayBeFloor({p.x, p.y, p.z}, config.floor);
  };
  const auto candidates =
      static_cast<size_t>(std::count_if(points.begin(), points.end(), may_be_floor));
  const size_t step = std::max<size_t>(
      1, candidates / static_cast<size_t>(std::max(1, config.floor.sample_points)));
  std::vector<Eigen::Vector3f> sample;
  sample.reserve(candidates / step + 1);
  size_t seen = 0;
  for (const ColouredPoint& p : points) {
    if (may_be_floor(p) && seen++ % step == 0) sample.emplace_back(p.x, p.y, p.z);
  }
  return sample;
}

// Two unit vectors spanning the floor plane.
std::pair<Eigen::Vector3d, Eigen::Vector3d> FloorAxes(const Eigen::Vector3d& normal) {
  const Eigen::Vector3d seed =
      std::abs(normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d u = (seed - seed.dot(normal) * normal).normalized();
  return {u, normal.cross(u)};
}

using Indices = std::vector<int>;

RgbdLeg Describe(const std::vector<Voxel>& band, const Indices& cluster, const CameraFloor& floor) {
  const auto [u, v] = FloorAxes(floor.normal);
  RgbdLeg leg;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  Eigen::Vector2d min_uv = Eigen::Vector2d::Constant(lo), max_uv = -min_uv;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const int index : cluster) {
    const Voxel& q = band[static_cast<size_t>(index)];
    const Eigen::Vector3d p = q.position.cast<double>();
    const double h = floor.normal.dot(p) + floor.offset;
    lo = std::min(lo, h);
    hi = std::max(hi, h);
    const Eigen::Vector2d on_floor(u.dot(p), v.dot(p));
    min_uv = min_uv.cwiseMin(on_floor);
    max_uv = max_uv.cwiseMax(on_floor);
    sum += p;
    AddColour(leg.histogram, q.r, q.g, q.b);
  }
  leg.points = static_cast<int>(cluster.size());
  leg.centre = sum / leg.points;
  leg.foot_height = lo;
  leg.height = hi - lo;
  leg.width = (max_uv - min_uv).maxCoeff();
  return leg;
}

bool IsLeg(const RgbdLeg& leg, const RgbdLegConfig& config) {
  return leg.foot_height <= config.max_foot_height && leg.height >= config.min_leg_height &&
         leg.height <= config.max_leg_height && leg.width <= config.max_leg_width &&
         leg.height >= config.upright_ratio * leg.width;
}

// The cluster's points cut in two at the emptiest strip across its widest floor direction, if
// that strip, in the middle half of the extent, is a gap (see RgbdLegConfig::split_gap_share).
std::optional<std::pair<Indices, Indices>> SplitAtGap(const std::vector<Voxel>& band,
                                                      const Indices& cluster,
                                                      const CameraFloor& floor,
                                                      const RgbdLegConfig& config) {
  const auto [u, v] = FloorAxes(floor.normal);
  std::vector<Eigen::Vector2d> on_floor;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const int index : cluster) {
    const Eigen::Vector3d p = band[static_cast<size_t>(index)].position.cast<double>();
    on_floor.emplace_back(u.dot(p), v.dot(p));
    mean += on_floor.back();
  }
  mean /= static_cast<double>(on_floor.size());
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& q : on_floor) spread += (q - mean) * (q - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(spread);
  const Eigen::Vector2d axis = solver.eigenvectors().col(1);  // the largest eigenvalue's
  std::vector<double> s;
  for (const Eigen::Vector2d& q : on_floor) s.push_back(axis.dot(q - mean));
  const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
  const int bins = std::max(1, static_cast<int>(std::ceil((*hi - *lo) / config.split_bin)));
  std::vector<int> count(static_cast<size_t>(bins), 0);
  for (const double x : s)
    ++count[static_cast<size_t>(
        std::min(bins - 1, static_cast<int>((x - *lo) / config.split_bin)))];
  int best = -1;
  for (int b = bins / 4; b < bins - bins / 4; ++b) {
    if (best < 0 || count[static_cast<size_t>(b)] < count[static_cast<size_t>(best)]) best = b;
  }
  const double average = static_cast<double>(s.size()) / bins;
  if (bins < 4 || best < 0 || count[static_cast<size_t>(best)] > config.split_gap_share * average) {
    return std::nullopt;
  }
  const double cut = *lo + (best + 0.5) * config.split_bin;
  std::pair<Indices, Indices> halves;
  for (size_t k = 0; k < s.size(); ++k) {
    (s[k] < cut ? halves.first : halves.second).push_back(cluster[k]);
  }
  return halves;
}

// The cluster's legs: its two halves if it is wider than one leg and has a gap, else itself.
void AddLegs(const std::vector<Voxel>& band, const Indices& cluster, const CameraFloor& floor,
             const RgbdLegConfig& config, std::vector<RgbdLeg>* legs) {
  RgbdLeg leg = Describe(band, cluster, floor);
  const auto halves = leg.width > config.split_min_width && leg.width <= 2 * config.max_leg_width
                          ? SplitAtGap(band, cluster, floor, config)
                          : std::nullopt;
  if (!halves) {
    if (IsLeg(leg, config)) legs->push_back(std::move(leg));
    return;
  }
  for (const Indices* half : {&halves->first, &halves->second}) {
    if (static_cast<int>(half->size()) < config.min_cluster_points) continue;
    RgbdLeg part = Describe(band, *half, floor);
    if (IsLeg(part, config)) legs->push_back(std::move(part));
  }
}

}  // namespace

int ColourBin(uint8_t r, uint8_t g, uint8_t b) {
  // Levels every 85: (c + 42) / 85 is 0..3 for c in 0..255, so no colour falls outside.
  auto level = [](uint8_t c) { return (c + 42) / 85; };
  return level(r) * 16 + level(g) * 4 + level(b);
}

void AddColour(ColourHistogram& histogram, uint8_t r, uint8_t g, uint8_t b) {
  // Per channel: the level below (0..2, so the one above is at most 3) and the share above.
  int low[3];
  double above[3];
  const uint8_t channel[3] = {r, g, b};
  for (int k = 0; k < 3; ++k) {
    low[k] = std::min(2, channel[k] / 85);
    above[k] = (channel[k] - 85.0 * low[k]) / 85.0;
  }
  for (int corner = 0; corner < 8; ++corner) {
    double weight = 1.0;
    int bin = 0;
    for (int k = 0; k < 3; ++k) {
      const bool up = (corner >> k) & 1;
      weight *= up ? above[k] : 1.0 - above[k];
      bin = bin * 4 + low[k] + (up ? 1 : 0);
    }
    histogram[static_cast<size_t>(bin)] += static_cast<float>(weight);
  }
}

double HistogramSimilarity(const ColourHistogram& a, const ColourHistogram& b) {
  double dot = 0, aa = 0, bb = 0;
  for (int k = 0; k < kColourBins; ++k) {
    dot += double{a[k]} * b[k];
    aa += double{a[k]} * a[k];
    bb += double{b[k]} * b[k];
  }
  return aa > 0 && bb > 0 ? dot / std::sqrt(aa * bb) : 0.0;
}

std::vector<LegPair> PairLegs(const std::vector<RgbdLeg>& legs, const CameraFloor& floor,
                              const RgbdLegConfig& config) {
  std::vector<LegPair> candidates;
  for (size_t i = 0; i < legs.size(); ++i) {
    for (size_t j = i + 1; j < legs.size(); ++j) {
      Eigen::Vector3d between = legs[j].centre - legs[i].centre;
      between -= between.dot(floor.normal) * floor.normal;  // apart along the floor
      const double similarity = HistogramSimilarity(legs[i].histogram, legs[j].histogram);
      if (between.norm() > config.max_pair_distance || between.norm() < config.min_pair_distance ||
          similarity < config.min_pair_similarity) {
        continue;
      }
      const Eigen::Vector3d middle = 0.5 * (legs[i].centre + legs[j].centre);
      const Eigen::Vector3d on_floor =
          middle - (floor.normal.dot(middle) + floor.offset) * floor.normal;
      candidates.push_back({static_cast<int>(i), static_cast<int>(j), on_floor, similarity});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const LegPair& a, const LegPair& b) { return a.similarity > b.similarity; });
  std::vector<bool> taken(legs.size(), false);
  std::vector<LegPair> pairs;
  for (const LegPair& p : candidates) {
    const auto first = static_cast<size_t>(p.first), second = static_cast<size_t>(p.second);
    if (taken[first] || taken[second]) continue;
    taken[first] = taken[second] = true;
    pairs.push_back(p);
  }
  return pairs;
}

RgbdLegs DetectRgbdLegs(std::span<const ColouredPoint> points, const RgbdLegConfig& config) {
  RgbdLegs result;
  if (!(config.voxel_size > 0 && config.cluster_tolerance > 0 && config.split_bin > 0 &&
        config.max_range > 0)) {
    throw std::invalid_argument("RgbdLegConfig: sizes and the range must be positive");
  }
  // The floor from a sample of every point, then the voxel grid over the band only: the floor,
  // most of the frame, is never downsampled (a third of the time it took).
  result.floor = FitGroundPlane(FloorSample(points, config), config.floor);
  if (!result.floor) return result;
  const CameraFloor& floor = *result.floor;
  VoxelGridBuilder grid(config.voxel_size);
  for (const ColouredPoint& p : points) {
    const double h = floor.normal.dot(Eigen::Vector3d(p.x, p.y, p.z)) + floor.offset;
    if (h >= config.band_min_height && h <= config.band_max_height && Usable(p, config.max_range)) {
      grid.Add(p.x, p.y, p.z, p.r, p.g, p.b);
    }
  }
  const std::vector<Voxel> band = grid.Voxels();
  const std::vector<Indices> clusters = EuclideanClusters(
      band, config.cluster_tolerance, config.min_cluster_points, config.max_cluster_points);
  result.clusters = static_cast<int>(clusters.size());
  for (const Indices& cluster : clusters) AddLegs(band, cluster, floor, config, &result.legs);
  result.pairs = PairLegs(result.legs, floor, config);
  return result;
}

}  // namespace cleanmap::perception

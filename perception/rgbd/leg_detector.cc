#include "perception/rgbd/leg_detector.h"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cleanmap::perception {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZRGB>;

Cloud::Ptr Downsampled(std::span<const ColouredPoint> points, double leaf) {
  Cloud::Ptr raw(new Cloud);
  raw->reserve(points.size());
  for (const ColouredPoint& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    pcl::PointXYZRGB q;
    q.x = p.x;
    q.y = p.y;
    q.z = p.z;
    q.r = p.r;
    q.g = p.g;
    q.b = p.b;
    raw->push_back(q);
  }
  Cloud::Ptr out(new Cloud);
  if (raw->empty()) return out;
  pcl::VoxelGrid<pcl::PointXYZRGB> grid;  // averages the colours of a voxel's points too
  const auto l = static_cast<float>(leaf);
  grid.setLeafSize(l, l, l);
  grid.setInputCloud(raw);
  grid.filter(*out);
  return out;
}

std::optional<FloorPlane> FitFloor(const Cloud::Ptr& cloud, const RgbdLegConfig& config) {
  if (cloud->size() < 3) return std::nullopt;
  pcl::SACSegmentation<pcl::PointXYZRGB> sac;
  sac.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setAxis(config.up.normalized().cast<float>());
  sac.setEpsAngle(config.floor_max_tilt_deg * M_PI / 180.0);
  sac.setDistanceThreshold(config.floor_distance);
  sac.setMaxIterations(config.floor_iterations);
  sac.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients model;
  sac.segment(inliers, model);
  if (model.values.size() != 4 || static_cast<double>(inliers.indices.size()) <
                                      config.floor_min_share * static_cast<double>(cloud->size())) {
    return std::nullopt;
  }
  Eigen::Vector3d n(model.values[0], model.values[1], model.values[2]);
  double d = model.values[3];
  const double norm = n.norm();
  n /= norm;
  d /= norm;
  if (n.dot(config.up) < 0) {  // oriented so that heights grow upwards
    n = -n;
    d = -d;
  }
  return FloorPlane{n, d};
}

// Two unit vectors spanning the floor plane.
std::pair<Eigen::Vector3d, Eigen::Vector3d> FloorAxes(const Eigen::Vector3d& normal) {
  const Eigen::Vector3d seed =
      std::abs(normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d u = (seed - seed.dot(normal) * normal).normalized();
  return {u, normal.cross(u)};
}

LegCandidate Describe(const Cloud& band, const pcl::PointIndices& cluster,
                      const FloorPlane& floor) {
  const auto [u, v] = FloorAxes(floor.normal);
  LegCandidate leg;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  Eigen::Vector2d min_uv = Eigen::Vector2d::Constant(lo), max_uv = -min_uv;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const int index : cluster.indices) {
    const pcl::PointXYZRGB& q = band[static_cast<size_t>(index)];
    const Eigen::Vector3d p(q.x, q.y, q.z);
    const double h = floor.normal.dot(p) + floor.offset;
    lo = std::min(lo, h);
    hi = std::max(hi, h);
    const Eigen::Vector2d on_floor(u.dot(p), v.dot(p));
    min_uv = min_uv.cwiseMin(on_floor);
    max_uv = max_uv.cwiseMax(on_floor);
    sum += p;
    leg.histogram[static_cast<size_t>(ColourBin(q.r, q.g, q.b))] += 1.0f;
  }
  leg.points = static_cast<int>(cluster.indices.size());
  leg.centre = sum / leg.points;
  leg.foot_height = lo;
  leg.height = hi - lo;
  leg.width = (max_uv - min_uv).maxCoeff();
  return leg;
}

bool IsLeg(const LegCandidate& leg, const RgbdLegConfig& config) {
  return leg.foot_height <= config.max_foot_height && leg.height >= config.min_leg_height &&
         leg.height <= config.max_leg_height && leg.width <= config.max_leg_width &&
         leg.height >= config.upright_ratio * leg.width;
}

}  // namespace

int ColourBin(uint8_t r, uint8_t g, uint8_t b) {
  // 256 / 4 = 64 values per level: 255 >> 6 is 3, the top level, so no colour falls outside.
  return (r >> 6) * 16 + (g >> 6) * 4 + (b >> 6);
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

std::vector<LegPair> PairLegs(const std::vector<LegCandidate>& legs, const FloorPlane& floor,
                              const RgbdLegConfig& config) {
  std::vector<LegPair> candidates;
  for (size_t i = 0; i < legs.size(); ++i) {
    for (size_t j = i + 1; j < legs.size(); ++j) {
      Eigen::Vector3d between = legs[j].centre - legs[i].centre;
      between -= between.dot(floor.normal) * floor.normal;  // apart along the floor
      const double similarity = HistogramSimilarity(legs[i].histogram, legs[j].histogram);
      if (between.norm() > config.max_pair_distance || similarity < config.min_pair_similarity) {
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
  const Cloud::Ptr cloud = Downsampled(points, config.voxel_size);
  result.floor = FitFloor(cloud, config);
  if (!result.floor) return result;
  const FloorPlane& floor = *result.floor;
  Cloud::Ptr band(new Cloud);
  for (const pcl::PointXYZRGB& q : *cloud) {
    const double h = floor.normal.dot(Eigen::Vector3d(q.x, q.y, q.z)) + floor.offset;
    if (h > config.floor_distance && h <= config.band_max_height) band->push_back(q);
  }
  if (band->empty()) return result;
  pcl::search::KdTree<pcl::PointXYZRGB>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZRGB>);
  tree->setInputCloud(band);
  pcl::EuclideanClusterExtraction<pcl::PointXYZRGB> clustering;
  clustering.setClusterTolerance(config.cluster_tolerance);
  clustering.setMinClusterSize(config.min_cluster_points);
  clustering.setMaxClusterSize(config.max_cluster_points);
  clustering.setSearchMethod(tree);
  clustering.setInputCloud(band);
  std::vector<pcl::PointIndices> clusters;
  clustering.extract(clusters);
  result.clusters = static_cast<int>(clusters.size());
  for (const pcl::PointIndices& cluster : clusters) {
    LegCandidate leg = Describe(*band, cluster, floor);
    if (IsLeg(leg, config)) result.legs.push_back(std::move(leg));
  }
  result.pairs = PairLegs(result.legs, floor, config);
  return result;
}

}  // namespace cleanmap::perception

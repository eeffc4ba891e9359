#include "perception/lidar/cluster_features.h"

#include <pcl/common/pca.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

constexpr int kSlices = 10;
constexpr int kIntensityBins = 25;

// Coordinates in the cluster's PCA eigenbasis about its mean, as pcl::PCA::project gives them
// (its eigenvector signs included). Fewer than 3 points have no basis: they are left as they are.
std::vector<Eigen::Vector3d> ProjectPca(const LidarCloud& cloud, const ClusterIndices& cluster) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(cluster.size());
  if (cluster.size() < 3) {
    for (int k : cluster) out.emplace_back(cloud[k].x, cloud[k].y, cloud[k].z);
    return out;
  }
  auto pcl_cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl_cloud->reserve(cluster.size());
  for (int k : cluster) pcl_cloud->emplace_back(cloud[k].x, cloud[k].y, cloud[k].z);
  pcl::PCA<pcl::PointXYZ> pca;
  pca.setInputCloud(pcl_cloud);
  pcl::PointCloud<pcl::PointXYZ> projected;
  pca.project(*pcl_cloud, projected);
  for (const auto& p : projected.points) out.emplace_back(p.x, p.y, p.z);
  return out;
}

}  // namespace

int FeatureCount(FeatureLayout layout) { return layout == FeatureLayout::kFlobot71 ? 71 : 61; }

std::string ToString(FeatureLayout layout) {
  return layout == FeatureLayout::kFlobot71 ? "flobot71" : "online61";
}

namespace {

// f3, f4: on the PCA-projected points; covariance about the sensor-frame centroid.
void AddMoments(const LidarCloud& cloud, const ClusterIndices& cluster, std::vector<double>& f) {
  const double n = static_cast<double>(cluster.size());
  const Eigen::Vector3d centroid = Centroid(cloud, cluster).cast<double>();
  const std::vector<Eigen::Vector3d> projected = ProjectPca(cloud, cluster);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : projected) {
    const Eigen::Vector3d d = p - centroid;
    covariance += d * d.transpose();
    inertia(0, 0) += p.y() * p.y() + p.z() * p.z();
    inertia(0, 1) -= p.x() * p.y();
    inertia(0, 2) -= p.x() * p.z();
    inertia(1, 1) += p.x() * p.x() + p.z() * p.z();
    inertia(1, 2) -= p.y() * p.z();
    inertia(2, 2) += p.x() * p.x() + p.y() * p.y();
  }
  covariance /= n;
  for (const Eigen::Matrix3d* m : {&covariance, &inertia}) {
    f.insert(f.end(), {(*m)(0, 0), (*m)(0, 1), (*m)(0, 2), (*m)(1, 1), (*m)(1, 2), (*m)(2, 2)});
  }
}

// f5 (+ f7): slices between min and max z, their x and y extents (and centroid norms).
void AddSlices(const LidarCloud& cloud, const ClusterIndices& cluster, FeatureLayout layout,
               std::vector<double>& f) {
  const Box3 box = BoundingBox(cloud, cluster);
  const double height = double(box.max.z()) - box.min.z();
  std::array<double, 2 * kSlices> extents{};
  std::array<double, kSlices> centroid_norms{};
  if (height > 0.0) {
    const double step = height / kSlices;
    std::array<Eigen::Vector2d, kSlices> lo, hi;
    std::array<Eigen::Vector3d, kSlices> sum;
    std::array<int, kSlices> count{};
    for (int s = 0; s < kSlices; ++s) {
      lo[s].setConstant(std::numeric_limits<double>::max());
      hi[s].setConstant(std::numeric_limits<double>::lowest());
      sum[s].setZero();
    }
    for (int k : cluster) {
      const LidarPoint& p = cloud[k];
      const int s = std::min(kSlices - 1, static_cast<int>((double(p.z) - box.min.z()) / step));
      lo[s] = lo[s].cwiseMin(Eigen::Vector2d(p.x, p.y));
      hi[s] = hi[s].cwiseMax(Eigen::Vector2d(p.x, p.y));
      sum[s] += Eigen::Vector3d(p.x, p.y, p.z);
      ++count[s];
    }
    for (int s = 0; s < kSlices; ++s) {
      if (count[s] == 0) continue;
      extents[2 * s] = hi[s].x() - lo[s].x();
      extents[2 * s + 1] = hi[s].y() - lo[s].y();
      centroid_norms[s] = (sum[s] / count[s]).squaredNorm();
    }
  }
  f.insert(f.end(), extents.begin(), extents.end());
  if (layout == FeatureLayout::kFlobot71) {
    f.insert(f.end(), centroid_norms.begin(), centroid_norms.end());
  }
}

// f6: intensity histogram, standard deviation, mean.
void AddIntensity(const LidarCloud& cloud, const ClusterIndices& cluster, std::vector<double>& f) {
  const double n = static_cast<double>(cluster.size());
  double sum = 0.0;
  float i_min = std::numeric_limits<float>::max(), i_max = std::numeric_limits<float>::lowest();
  for (int k : cluster) {
    sum += cloud[k].intensity;
    i_min = std::min(i_min, cloud[k].intensity);
    i_max = std::max(i_max, cloud[k].intensity);
  }
  const double mean = sum / n;
  std::array<double, kIntensityBins> histogram{};
  double deviation = 0.0;
  const double width = (double(i_max) - i_min) / kIntensityBins;
  for (int k : cluster) {
    const double v = cloud[k].intensity;
    deviation += (v - mean) * (v - mean);
    const int bin = width > 0.0 ? std::min(kIntensityBins - 1,
                                           static_cast<int>(std::floor((v - i_min) / width)))
                                : kIntensityBins - 1;  // the reference's 0/0 case, see header
    ++histogram[static_cast<size_t>(bin)];
  }
  f.insert(f.end(), histogram.begin(), histogram.end());
  f.push_back(std::sqrt(deviation / n));
  f.push_back(mean);
}

}  // namespace

std::vector<double> ComputeClusterFeatures(const LidarCloud& cloud, const ClusterIndices& cluster,
                                           FeatureLayout layout) {
  if (cluster.empty()) throw InvalidInput("a cluster needs at least one point");
  std::vector<double> f;
  f.reserve(static_cast<size_t>(FeatureCount(layout)));
  // f1, f2
  f.push_back(static_cast<double>(cluster.size()));
  double min_d2 = std::numeric_limits<double>::max();
  for (int k : cluster) {
    const LidarPoint& p = cloud[k];
    min_d2 = std::min(min_d2, double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
  }
  f.push_back(min_d2);
  AddMoments(cloud, cluster, f);
  AddSlices(cloud, cluster, layout, f);
  AddIntensity(cloud, cluster, f);
  return f;
}

}  // namespace cleanmap::perception

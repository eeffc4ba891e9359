// The reference clustering the lidar tests and benchmark compare against: PCL's kd-tree
// EuclideanClusterExtraction on a subset of a cloud, as the FLOBOT code runs it per ring.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <memory>
#include <vector>

#include "perception/lidar/lidar_types.h"

namespace cleanmap::testing {

inline pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const perception::LidarCloud& cloud) {
  auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  out->reserve(cloud.size());
  for (const auto& p : cloud) out->emplace_back(p.x, p.y, p.z);
  return out;
}

inline std::vector<perception::ClusterIndices> PclEuclideanClusters(
    const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, const std::vector<int>& indices,
    float tolerance, int min_points, int max_points) {
  auto subset = std::make_shared<std::vector<int>>(indices);
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud, subset);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(min_points);
  ec.setMaxClusterSize(max_points);
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  ec.setIndices(subset);
  std::vector<pcl::PointIndices> found;
  ec.extract(found);
  std::vector<perception::ClusterIndices> clusters;
  for (auto& f : found) clusters.push_back(std::move(f.indices));
  return clusters;
}

}  // namespace cleanmap::testing

// Point and cluster types of the 3D-lidar pipeline. Sensor frame: x forward, y left, z up,
// origin at the lidar's optical centre (frames.h says how it reaches the map).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace cleanmap::perception {

struct LidarPoint {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
  float intensity = 0.0f;
};
using LidarCloud = std::vector<LidarPoint>;

// Indices into the cloud a cluster was found in.
using ClusterIndices = std::vector<int>;

struct Box3 {
  Eigen::Vector3f min = Eigen::Vector3f::Zero();
  Eigen::Vector3f max = Eigen::Vector3f::Zero();
  Eigen::Vector3f size() const { return max - min; }
};

Box3 BoundingBox(const LidarCloud& cloud, const ClusterIndices& indices);
Eigen::Vector3f Centroid(const LidarCloud& cloud, const ClusterIndices& indices);

}  // namespace cleanmap::perception

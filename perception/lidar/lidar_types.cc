#include "perception/lidar/lidar_types.h"

#include <limits>

namespace cleanmap::perception {

Box3 BoundingBox(const LidarCloud& cloud, const ClusterIndices& indices) {
  Box3 box;
  box.min.setConstant(std::numeric_limits<float>::max());
  box.max.setConstant(std::numeric_limits<float>::lowest());
  for (int k : indices) {
    const Eigen::Vector3f p(cloud[k].x, cloud[k].y, cloud[k].z);
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  if (indices.empty()) box = Box3{};
  return box;
}

Eigen::Vector3f Centroid(const LidarCloud& cloud, const ClusterIndices& indices) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k : indices) sum += Eigen::Vector3d(cloud[k].x, cloud[k].y, cloud[k].z);
  if (indices.empty()) return Eigen::Vector3f::Zero();
  return (sum / static_cast<double>(indices.size())).cast<float>();
}

}  // namespace cleanmap::perception

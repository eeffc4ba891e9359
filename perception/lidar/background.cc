#include "perception/lidar/background.h"

namespace cleanmap::perception {

LidarCloud WithoutStructure(const LidarCloud& cloud, const Eigen::Isometry3d& map_from_sensor,
                            const IsStructure& is_structure) {
  // Only x and y are needed: the first two rows of the transform.
  const Eigen::Matrix<double, 2, 3> rotation = map_from_sensor.linear().topRows<2>();
  const Eigen::Vector2d offset = map_from_sensor.translation().head<2>();
  LidarCloud kept;
  kept.reserve(cloud.size());
  for (const LidarPoint& p : cloud) {
    const Eigen::Vector2d m = rotation * Eigen::Vector3d(p.x, p.y, p.z) + offset;
    if (!is_structure(m.x(), m.y())) kept.push_back(p);
  }
  return kept;
}

std::vector<Eigen::Vector3f> StaticMapPoints(const LidarCloud& cloud,
                                             const Eigen::Isometry3d& map_from_sensor) {
  std::vector<Eigen::Vector3f> points;
  points.reserve(cloud.size() / 4 + 1);
  const Eigen::Isometry3f to_map = map_from_sensor.cast<float>();
  for (size_t k = 0; k < cloud.size(); k += 4) {
    points.push_back(to_map * Eigen::Vector3f(cloud[k].x, cloud[k].y, cloud[k].z));
  }
  return points;
}

}  // namespace cleanmap::perception

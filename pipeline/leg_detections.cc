#include "pipeline/leg_detections.h"

#include <cmath>

namespace cleanmap::pipeline {

std::vector<maps::Detection> LegDetectionsInMap(const std::vector<perception::LegPerson>& people,
                                                const Eigen::Isometry3d& map_from_laser, double t) {
  const Eigen::Vector3d origin = map_from_laser.translation();
  const Eigen::Vector3d axis = map_from_laser.linear().col(0);
  const double yaw = std::atan2(axis.y(), axis.x());
  std::vector<maps::Detection> detections;
  detections.reserve(people.size());
  for (const auto& person : people) {
    const Eigen::Vector3d p =
        map_from_laser * Eigen::Vector3d(person.position.x(), person.position.y(), 0.0);
    maps::Detection d{t, p.x(), p.y(), 0.0, person.probability};
    d.sensor_x = origin.x();
    d.sensor_y = origin.y();
    d.sensor_yaw = yaw;
    detections.push_back(d);
  }
  return detections;
}

}  // namespace cleanmap::pipeline

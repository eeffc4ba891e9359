#include "pipeline/rgbd_detections.h"

#include <algorithm>
#include <cmath>

#include "perception/floor/floor_types.h"

namespace cleanmap::pipeline {
namespace {

maps::Detection At(const Eigen::Vector3d& map, double t, double probability,
                   const Eigen::Isometry3d& map_from_camera) {
  const Eigen::Vector3d axis = map_from_camera.linear().col(0);
  maps::Detection d{t, map.x(), map.y(), map.z(), probability};
  d.sensor_x = map_from_camera.translation().x();
  d.sensor_y = map_from_camera.translation().y();
  d.sensor_yaw = std::atan2(axis.y(), axis.x());
  return d;
}

// `seen` moved `behind` further from the camera, horizontally.
Eigen::Vector3d Behind(Eigen::Vector3d seen, const Eigen::Isometry3d& map_from_camera,
                       double behind) {
  Eigen::Vector2d ray = seen.head<2>() - map_from_camera.translation().head<2>();
  const double range = ray.norm();
  if (range > 1e-6) seen.head<2>() += ray / range * behind;
  return seen;
}

}  // namespace

RgbdDetections RgbdDetectionsInMap(const perception::RgbdPeople& people,
                                   const Eigen::Isometry3d& map_from_camera, double t,
                                   const perception::RgbdPeopleConfig& config) {
  const double max_upper_body_score = config.upper_body.max_score;
  Eigen::Isometry3d map_from_optical = map_from_camera;
  map_from_optical.linear() = map_from_camera.linear() * perception::BodyFromOptical();
  RgbdDetections out;
  for (const perception::UpperBody& body : people.upper_bodies.detections) {
    // The score is a mean squared difference below max_upper_body_score: 1 for a perfect match.
    const double probability = std::clamp(1.0 - body.score / max_upper_body_score, 0.0, 1.0);
    const Eigen::Vector3d centre = Behind(map_from_optical * body.position, map_from_camera,
                                          config.upper_body_centre_behind_m);
    out.upper_bodies.push_back(At(centre, t, probability, map_from_camera));
  }
  for (const perception::LegPair& pair : people.legs.pairs) {
    Eigen::Vector3d map =
        Behind(map_from_optical * pair.position, map_from_camera, config.legs_centre_behind_m);
    map.z() = 0;
    out.legs.push_back(At(map, t, std::clamp(pair.similarity, 0.0, 1.0), map_from_camera));
  }
  return out;
}

}  // namespace cleanmap::pipeline

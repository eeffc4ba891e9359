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

}  // namespace

RgbdDetections RgbdDetectionsInMap(const perception::RgbdPeople& people,
                                   const Eigen::Isometry3d& map_from_camera, double t,
                                   double max_upper_body_score) {
  Eigen::Isometry3d map_from_optical = map_from_camera;
  map_from_optical.linear() = map_from_camera.linear() * perception::BodyFromOptical();
  RgbdDetections out;
  for (const perception::UpperBody& body : people.upper_bodies.detections) {
    // The score is a mean squared difference below max_upper_body_score: 1 for a perfect match.
    const double probability = std::clamp(1.0 - body.score / max_upper_body_score, 0.0, 1.0);
    out.upper_bodies.push_back(
        At(map_from_optical * body.position, t, probability, map_from_camera));
  }
  for (const perception::LegPair& pair : people.legs.pairs) {
    Eigen::Vector3d map = map_from_optical * pair.position;
    map.z() = 0;
    out.legs.push_back(At(map, t, std::clamp(pair.similarity, 0.0, 1.0), map_from_camera));
  }
  return out;
}

}  // namespace cleanmap::pipeline

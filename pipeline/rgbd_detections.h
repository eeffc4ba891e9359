// People found by the forward RGB-D camera as map-frame detections of the "upper_body" and
// "rgbd_legs" detectors, each carrying the camera's map pose for the tracker's polar model: a
// depth camera measures bearing well and range with an error that grows with it.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "mapstore/types.h"
#include "perception/rgbd/rgbd_people.h"

namespace cleanmap::pipeline {

struct RgbdDetections {
  std::vector<maps::Detection> upper_bodies;  // "upper_body"; z: the box centre's height
  std::vector<maps::Detection> legs;          // "rgbd_legs"; z 0, between the feet
};

// map_from_camera: the camera's body frame (x forward, y left, z up) in the map. Each person is
// put config.*_centre_behind_m behind what the camera saw, along its horizontal ray.
RgbdDetections RgbdDetectionsInMap(const perception::RgbdPeople& people,
                                   const Eigen::Isometry3d& map_from_camera, double t,
                                   const perception::RgbdPeopleConfig& config);

}  // namespace cleanmap::pipeline

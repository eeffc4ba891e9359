// People found by the 2D laser's leg detector as map-frame detections of the "legs" detector,
// carrying the laser's map pose for the tracker's polar model (the same for replay and live).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "mapstore/types.h"
#include "perception/laser/leg_detector.h"

namespace cleanmap::pipeline {

std::vector<maps::Detection> LegDetectionsInMap(const std::vector<perception::LegPerson>& people,
                                                const Eigen::Isometry3d& map_from_laser, double t);

}  // namespace cleanmap::pipeline

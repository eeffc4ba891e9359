// A planar 2D laser at leg height (a Hokuyo-class scanner on the scrubber's front bumper): the
// geometry of leg_tracker's training scans by default (768 beams over 270 degrees, 0.35 degree
// steps, 11 m), so the shipped leg forest sees what it was trained on; Gaussian range noise.
#pragma once

#include <Eigen/Geometry>

#include "perception/laser/laser_scan.h"
#include "sim/world.h"

namespace cleanmap::sim {

struct Scan2dConfig {
  double angle_min = -2.3561945;
  double angle_increment = 0.00613592332;
  int beams = 768;
  double range_min = 0.03, range_max = 11.0;
  double range_noise_m = 0.003;
};

// map_from_laser: the laser's pose in the map frame (its scan plane is its x-y plane; the
// height of the plane above the floor is the translation's z).
perception::LaserScan RenderScan2d(const World& world, const Eigen::Isometry3d& map_from_laser,
                                   const Scan2dConfig& config, unsigned seed);

}  // namespace cleanmap::sim

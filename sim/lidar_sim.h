// A VLP-16 ray-cast of the world: 16 beams from -15 to +15 degrees every 2 degrees, one firing
// every `azimuth_step_deg` (0.2 degrees at 10 Hz: 28,800 rays), Gaussian range noise and
// material-dependent intensity. Points are returned in the sensor frame (x forward, y left, z up).
#pragma once

#include <Eigen/Geometry>

#include "perception/lidar/lidar_types.h"
#include "sim/world.h"

namespace cleanmap::sim {

struct Vlp16Config {
  double azimuth_step_deg = 0.2;
  double range_noise_m = 0.01;
  double max_range_m = 100.0;
};

perception::LidarCloud RenderVlp16(const World& world, const Eigen::Isometry3d& map_from_sensor,
                                   const Vlp16Config& config, unsigned seed);

}  // namespace cleanmap::sim

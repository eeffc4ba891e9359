// The scrubber's forward RGB-D camera (the FLOBOT Xtion at 0.55 m, looking ahead): depth and
// colour ray-cast from the world, registered, at any resolution. Depth is the optical-axis
// distance in mm with the structured-light noise model, 0 beyond range; colour is what people
// wear (one colour for both legs, another for the torso and arms, skin for the head), shaded a
// little by distance, with sensor noise.
#pragma once

#include <Eigen/Geometry>

#include "perception/floor/floor_types.h"
#include "sim/world.h"

namespace cleanmap::sim {

struct ForwardCameraConfig {
  int width = 640, height = 480;
  perception::CameraIntrinsics intrinsics;  // for width x height (525 px, the centre)
  perception::DepthNoiseModel noise;
  bool depth_noise = true;
  double max_range_m = 8.0;  // the Xtion's: farther is no depth (and black)
  double colour_noise = 4;   // +- grey levels
};

// The intrinsics of the reference 640x480 camera for an image `width` wide (3:4).
perception::CameraIntrinsics ForwardIntrinsics(int width);

struct ForwardFrame {
  perception::DepthImage depth;
  perception::ColorImage color;
};

// map_from_camera: the camera's body frame (x forward, y left, z up) in the map; its height above
// the floor is the translation's z.
ForwardFrame RenderForwardCamera(const World& world, const Eigen::Isometry3d& map_from_camera,
                                 const ForwardCameraConfig& config, unsigned seed);

}  // namespace cleanmap::sim

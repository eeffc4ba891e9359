// One frame of the forward RGB-D camera through both of its people detectors: upper bodies from
// the depth image, leg pairs from the registered coloured points. Colour is optional: without it
// legs are paired by their distance alone (every histogram is the same). The colour image is
// only read here, never kept (docs/privacy.md).
// Frames: pixels of the depth image (colour registered to it); positions in the camera's optical
// frame (x right, y down, z forward, metres).
#pragma once

#include <vector>

#include "perception/floor/floor_types.h"
#include "perception/rgbd/leg_detector.h"
#include "perception/rgbd/upper_body_detector.h"

namespace cleanmap::perception {

struct RgbdPeopleConfig {
  UpperBodyConfig upper_body;
  RgbdLegConfig legs;
  bool find_legs = true;
};

struct RgbdFrame {
  DepthImage depth;
  ColorImage color;  // empty, or the depth image's size, registered to it
  CameraIntrinsics intrinsics;
};

struct RgbdPeople {
  UpperBodies upper_bodies;
  RgbdLegs legs;
};

// InvalidInput for an empty depth image or a colour image of another size.
RgbdPeople DetectRgbdPeople(const RgbdFrame& frame, const DepthTemplate& upper_body,
                            const RgbdPeopleConfig& config);

// The depth image's pixels as optical-frame points with their colour (black without one),
// NaN where there is no depth: an organised cloud, row-major.
std::vector<ColouredPoint> ColouredPoints(const RgbdFrame& frame);

}  // namespace cleanmap::perception

// One frame of the forward RGB-D camera through both of its people detectors: upper bodies from
// the depth image, leg pairs from the registered coloured points. Colour is optional: without it
// legs are paired by their distance alone (every histogram is the same). The colour image is
// only read here, never kept (docs/privacy.md).
// Frames: pixels of the depth image (colour registered to it); positions in the camera's optical
// frame (x right, y down, z forward, metres).
#pragma once

#include <span>
#include <vector>

#include "perception/floor/floor_types.h"
#include "perception/rgbd/leg_detector.h"
#include "perception/rgbd/upper_body_detector.h"

namespace cleanmap::perception {

struct RgbdPeopleConfig {
  UpperBodyConfig upper_body;
  RgbdLegConfig legs;
  bool find_legs = true;
  // How far behind what the camera sees a person's centre is, along its ray: an upper body's
  // depth is the front of the head and shoulders, a leg pair's the front of the legs. Measured
  // against the simulator's truth on training seeds (bench/rgbd_calibration.sh); applied where
  // detections become people in the map (pipeline/rgbd_detections.h).
  double upper_body_centre_behind_m = 0.10;
  double legs_centre_behind_m = 0.03;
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

// An organised cloud (row-major, `width` points a row; NaN or z <= 0: no depth) as the frame it
// came from: depth in mm, colour if `colour`, and the intrinsics fitted to its points (u and v
// are linear in x / z and y / z). InvalidInput if the sizes disagree or fewer than 100 points
// have depth.
RgbdFrame FrameFromOrganisedCloud(std::span<const ColouredPoint> points, int width, int height,
                                  bool colour);

// A picture of what was found, for people to look at: the depth image in grey (near is light),
// never the colour image, with each upper body's box and score and each leg pair's mark.
ColorImage DrawRgbdPeople(const RgbdFrame& frame, const RgbdPeople& people);

// The depth image's pixels as optical-frame points with their colour (black without one),
// NaN where there is no depth: an organised cloud, row-major.
std::vector<ColouredPoint> ColouredPoints(const RgbdFrame& frame);

}  // namespace cleanmap::perception

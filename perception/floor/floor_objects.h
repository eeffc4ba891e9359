// Objects on the floor: pixels that stand above the floor surface by more than k sigma(z) (the
// depth noise at their range), grouped into connected components with position, footprint and
// height. Their pixels, widened by a margin, are kept out of dirt detection.
#pragma once

#include <vector>

#include "perception/floor/floor_model.h"

namespace cleanmap::perception {

struct FloorObjectConfig {
  double min_sigmas = 3.0;      // protrude more than k sigma(z)...
  double min_height_m = 0.008;  // ...and at least this much
  int min_pixels = 30;          // smaller components are noise
  int exclusion_margin_px = 8;  // around objects (their lowest centimetre reads as floor)
};

struct FloorObject {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // camera frame, on the floor below it
  double width_m = 0, length_m = 0;                    // footprint along the floor axes s, t
  double height_m = 0;                                 // highest point above the floor
  int pixels = 0;
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;  // bounding box in the image, inclusive
};

struct FloorSegmentation {
  MaskImage floor;     // pixels on the floor surface (within k sigma), not ignored
  MaskImage excluded;  // objects with their margin, ignored pixels, no depth
  std::vector<FloorObject> objects;
  double floor_fraction = 0;  // of all pixels
};

FloorSegmentation SegmentFloor(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                               const FloorModel& floor, const MaskImage& ignore,
                               const DepthNoiseModel& noise, const FloorObjectConfig& config);

}  // namespace cleanmap::perception

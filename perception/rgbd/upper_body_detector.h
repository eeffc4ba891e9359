// Standing and walking people's heads and shoulders in one depth frame of the forward camera:
// the STRANDS upper-body detector, as FLOBOT adapted it, written here from its description
// (perception/rgbd/README.md).
//   1. the floor (ground_plane.h) from the back-projected depth;
//   2. regions of interest: what stands 0.1-2.5 m above the floor, piled into a floor grid (each
//      point weighted by its squared depth, which makes up for far things having fewer pixels),
//      smoothed, thresholded, split into connected components; one whose top is 1.0-2.1 m above the
//      floor is a person-sized thing, and its box in the image spans it from the top to the floor;
//   3. the head-and-shoulders depth template slid over the top of each box, scaled so that the
//      template is a third of the person's height, near the heads its silhouette shows, with
//      every window's depth normalised by its centre's median;
//   4. windows whose mean squared difference from the template is below max_score, after
//      greedy non-maximum suppression, are the upper bodies.
// Frames: pixels (u right, v down) of the depth image; 3D positions in the camera's optical frame
// (x right, y down, z forward, metres); heights above the fitted floor. OpenCV stays in the .cc.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "perception/floor/floor_types.h"
#include "perception/rgbd/ground_plane.h"

namespace cleanmap::perception {

// A normalised depth template: 1 about the depth at its centre, 0 where nothing is.
struct DepthTemplate {
  int width = 0, height = 0;
  std::vector<float> values;  // row-major
};

// The ROS-parameter YAML of the reference (upper_body_detector: {x_size, y_size,
// upper_body_template: [...]}). InvalidInput when it is not that, or the sizes disagree.
DepthTemplate ParseUpperBodyTemplate(std::string_view yaml);
DepthTemplate ReadUpperBodyTemplate(const std::string& path);

struct UpperBodyConfig {
  GroundPlaneConfig floor;
  int floor_stride_px = 4;  // the floor is fitted on every n-th pixel in both directions
  double min_depth = 0.1;   // m: depth outside [min_depth, max_depth] is no point
  double max_depth = 7.0;
  // Regions of interest: a grid on the floor, x across and z ahead of the camera.
  double region_min_height = 0.1;  // m above the floor
  double region_max_height = 2.5;
  double grid_half_width = 3.0;  // m either side
  double grid_length = 7.0;      // m ahead
  double grid_cell = 0.05;       // m
  double grid_sigma_cells = 2.0;
  int grid_kernel_cells = 13;
  // Each point adds z^2 / grid_reference_depth to its cell: a surface's pixels thin out with the
  // square of its distance, so this makes a cell's sum the area standing in it, alike near and
  // far (the reference adds z, with which a person 5 m off no longer makes a region). At
  // grid_reference_depth the sum is the reference's.
  double grid_reference_depth = 2.5;  // m
  // Of the smoothed sum, at the reference's 525 px focal length; scaled with fx * fy, so that a
  // frame at half the resolution (a quarter of the pixels per person) is judged alike.
  double grid_threshold = 500;
  int min_region_cells = 10;
  double min_top_height = 1.0;  // m: a person's head is this high above the floor...
  double max_top_height = 2.1;  // ...at most
  double box_widen = 0.2;       // of the box's width, shared by its two sides
  // Matching the template.
  int template_side_px = 30;   // the template is resampled to this...
  int person_height_px = 90;   // ...and the crop so that the person is this tall
  double crop_raise = 0.1;     // the crop starts this share of the box's height above it...
  double crop_height = 0.6;    // ...and is this share of the box tall
  double depth_margin = 0.2;   // m beyond the region's depth extent still kept in the crop
  int min_component_px = 10;   // a silhouette in the crop, tested alone
  int pad_width_px = 30;       // added around each silhouette, shared by its two sides...
  int pad_below_px = 20;       // ...and below it, so windows may hang over its edges
  double head_sigma_px = 3.0;  // smoothing of the silhouette's top edge
  int search_rows = 2;         // windows tried per head: rows x columns, stride apart...
  int search_columns = 11;
  int search_stride_px = 3;
  int search_above_px = 3;  // ...from this far above the head's top
  int scales = 1;           // template sizes tried, each scale_step times the last
  double scale_step = 1.03;
  int median_patch_px = 10;      // at the window's centre, for the depth normalisation
  int min_window_area_px = 450;  // of the window inside the silhouette's image
  double max_score = 0.25;       // mean squared difference from the template
  double max_overlap = 0.3;      // intersection over union of two kept boxes at most
};

struct UpperBody {
  int u = 0, v = 0, side = 0;  // square box in the depth image: top-left, pixels
  double score = 0;            // mean squared difference from the template: lower is better
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // box centre at its median depth
  double height = 0;                                   // m, of the position above the floor
};

struct UpperBodies {
  std::optional<CameraFloor> floor;  // none: no regions, no detections
  int regions = 0;                   // of a person's height, before the template
  std::vector<UpperBody> detections;
};

UpperBodies DetectUpperBodies(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                              const DepthTemplate& upper_body, const UpperBodyConfig& config);

}  // namespace cleanmap::perception

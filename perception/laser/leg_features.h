// Segments of a planar scan and the geometric features that tell legs from walls, shelf corners
// and table legs (after Arras, Mozos and Burgard, "Using Boosted Features for the Detection of
// People in 2D Range Data", ICRA 2007, the feature set leg_tracker also uses).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "perception/laser/laser_scan.h"

namespace cleanmap::perception {

struct SegmentationConfig {
  double jump_distance_m = 0.13;  // consecutive returns further apart start a new segment
  int min_points = 3;
  double max_width_m = 0.8;  // wider segments are walls or furniture, never a leg
};

struct ScanSegment {
  std::vector<Eigen::Vector2d> points;  // laser frame, in beam order
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
};

std::vector<ScanSegment> SegmentScan(const LaserScan& scan, const SegmentationConfig& config);

inline constexpr int kLegFeatureCount = 12;
using LegFeatures = std::array<float, kLegFeatureCount>;

// Point count, width, linearity, circularity, circle radius, boundary length and regularity,
// mean curvature, mean angular difference, spread around the centroid, median deviation, range.
// No features of the segment's surroundings: in leg_tracker's labelled scans everything around
// a labelled leg was blanked, so a forest would learn the blanking, not the leg.
LegFeatures ComputeLegFeatures(const ScanSegment& segment);

}  // namespace cleanmap::perception

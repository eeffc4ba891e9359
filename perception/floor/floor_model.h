// The floor in a depth image: a RANSAC plane with depth-dependent inlier thresholds, refined by
// least squares and then bent into a quadratic surface, because real floors are not flat (the
// FLOBOT paper's argument for a curved model): heights are measured against that surface.
#pragma once

#include <optional>

#include "perception/floor/floor_types.h"

namespace cleanmap::perception {

struct FloorModelConfig {
  DepthNoiseModel noise;
  double inlier_sigmas = 3.0;  // a floor point lies within k sigma(z) of the model
  double max_range_m = 4.0;    // depth beyond this is not used for the fit
  int sample_stride_px = 6;    // fit on every n-th pixel in both directions
  int ransac_iterations = 150;
  double min_inlier_fraction = 0.2;  // of the sampled valid pixels, or there is no floor
  bool curved = true;                // fit the quadratic correction
  unsigned seed = 7;
};

// Plane n.p = d in the camera frame (|n| = 1, n towards the camera), then a quadratic in plane
// coordinates (s, t) added to it: height(p) = n.p - d - q(s, t).
struct FloorModel {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();
  double offset = 0;
  Eigen::Vector3d axis_s = Eigen::Vector3d::UnitX(), axis_t = Eigen::Vector3d::UnitZ();
  Eigen::Matrix<double, 6, 1> quadratic = Eigen::Matrix<double, 6, 1>::Zero();  // 1 s t s2 st t2
  int inliers = 0;
  double inlier_fraction = 0;

  // Signed height above the floor surface (metres, positive towards the camera). Inline: the
  // fit evaluates it for every sample several times a frame.
  double Height(const Eigen::Vector3d& p) const {
    const double s = axis_s.dot(p), t = axis_t.dot(p);
    const auto& q = quadratic;
    return normal.dot(p) - offset -
           (q(0) + q(1) * s + q(2) * t + q(3) * s * s + q(4) * s * t + q(5) * t * t);
  }
  // Where the ray through pixel (u, v) meets the floor surface, if in front of the camera.
  std::optional<Eigen::Vector3d> Intersect(const CameraIntrinsics& k, double u, double v) const;
};

// Throws InvalidInput when no floor is found (too few valid or inlier pixels). `ignore` may be
// empty; its non-zero pixels are not used.
FloorModel FitFloor(const DepthImage& depth, const CameraIntrinsics& intrinsics,
                    const MaskImage& ignore, const FloorModelConfig& config);

}  // namespace cleanmap::perception

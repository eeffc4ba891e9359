// The floor as the forward RGB-D camera sees it, for both of its people detectors: RANSAC over
// planes whose normal is within max_tilt_deg of `up`, on points well below the camera, refined
// by least squares on the winner's inliers. Written here rather than taken from PCL: PCL's
// segmentation module links libpcl_ml, which carries its own copy of libsvm's symbols and would
// shadow the lidar detector's libsvm in the server.
// Frames: the camera's optical frame (x right, y down, z forward, metres).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>

namespace cleanmap::perception {

struct CameraFloor {
  Eigen::Vector3d normal;  // unit, towards `up`
  double offset = 0;       // normal.dot(p) + offset is p's height above the floor
  double Height(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
};

struct GroundPlaneConfig {
  Eigen::Vector3d up{0, -1, 0};  // the floor's normal as the camera is mounted (optical: -y)
  double max_tilt_deg = 30;      // a floor candidate's normal within this of `up`
  double distance = 0.02;        // m, inlier distance
  int iterations = 200;          // RANSAC hypotheses
  int sample_points = 3000;      // RANSAC runs on about this many points, evenly spread...
  double below_camera = 0.2;     // ...of those at least this far (m) below the camera
  double min_share = 0.05;       // of the sample are inliers, or there is no floor
  unsigned seed = 1;             // the same frame gives the same floor
};

// Whether p may be floor: at least below_camera below the camera along `up`.
bool MayBeFloor(const Eigen::Vector3f& p, const GroundPlaneConfig& config);

// `sample`: points that may be floor (an even spread of them, about sample_points). None when
// no plane within the tilt holds min_share of the sample, or the plane passes closer than
// below_camera to the camera (the edge of the view, where things are cut off, is no floor).
std::optional<CameraFloor> FitGroundPlane(std::span<const Eigen::Vector3f> sample,
                                          const GroundPlaneConfig& config);

}  // namespace cleanmap::perception

// Which points of a lidar cloud are floor. The reference drops everything below a fixed z in the
// sensor frame (-0.8 m), which for a lidar mounted at the paper's 0.8 m is the floor itself: half
// of the noisy floor returns survive and glue the people standing on it into floor-sized
// clusters. Here the floor is what it is: a plane fitted to the cloud's low returns (or the
// known mount height), and a point is ground when it is less than a margin above it.
#pragma once

#include <Eigen/Core>

#include "perception/lidar/lidar_types.h"

namespace cleanmap::perception {

enum class GroundModel {
  kPassThrough,   // the reference: z within [z_min, z_max] in the sensor frame, no floor model
  kSensorHeight,  // the floor is the plane z = -sensor_height (a level mount)
  kFittedPlane,   // a plane fitted to each frame's floor returns, near z = -sensor_height
};

struct GroundConfig {
  GroundModel model = GroundModel::kFittedPlane;
  float sensor_height = 0.8f;  // lidar above the floor when the caller does not say, metres
  float margin = 0.12f;        // a point less than this above the floor is ground, metres
  // The plane is fitted to points within fit_band of the expected floor and fit_range of the
  // sensor (horizontally); a fit tilted more than max_tilt_deg, or lying more than fit_band from
  // where the mount puts the floor, or made of fewer than min_fit_points, is not believed and the
  // mount's plane is used.
  float fit_band = 0.25f;
  float fit_range = 15.0f;
  float max_tilt_deg = 8.0f;
  int min_fit_points = 200;
};

// The floor in the sensor frame: a point's height above it is normal . p + offset.
struct FloorPlane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float offset = 0.0f;
  bool fitted = false;  // false: the mount's plane
  float HeightOf(const LidarPoint& p) const {
    return normal.x() * p.x + normal.y() * p.y + normal.z() * p.z + offset;
  }
};

// The floor under a lidar `sensor_height` above it (kFittedPlane fits it; the others return the
// mount's plane).
FloorPlane EstimateFloor(const LidarCloud& cloud, float sensor_height, const GroundConfig& config);

// The points above the ground and at most z_max in the sensor frame, in cloud order. With
// kPassThrough: those with z in [z_min, z_max].
ClusterIndices PointsAboveGround(const LidarCloud& cloud, float sensor_height, float z_min,
                                 float z_max, const GroundConfig& config);
// The same with the floor already estimated (EstimateFloor) by the caller.
ClusterIndices PointsAboveGround(const LidarCloud& cloud, const FloorPlane& floor, float z_min,
                                 float z_max, const GroundConfig& config);

}  // namespace cleanmap::perception

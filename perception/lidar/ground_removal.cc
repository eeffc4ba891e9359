#include "perception/lidar/ground_removal.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>

namespace cleanmap::perception {
namespace {

// z = a x + b y + c by least squares over the points within `band` of the current plane (and
// within `range2` of the sensor, horizontally). A single fit over a band as wide as the mount's
// uncertainty would be pulled up by the lowest centimetres of legs, shelves and walls, and would
// miss the far floor of a tilted mount; each pass narrows the band around the last fit and looks
// again at the whole cloud, so it settles on the thin sheet of floor returns.
bool FitPlane(const LidarCloud& cloud, float range2, float band, int min_points,
              Eigen::Vector3d& abc) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atz = Eigen::Vector3d::Zero();
  int used = 0;
  // Every third return: a plane needs hundreds of points, a frame has tens of thousands.
  for (size_t k = 0; k < cloud.size(); k += 3) {
    const LidarPoint& p = cloud[k];
    const double predicted = abc.x() * p.x + abc.y() * p.y + abc.z();
    if (!(std::abs(p.z - predicted) <= band) || p.x * p.x + p.y * p.y > range2) continue;
    const Eigen::Vector3d row(p.x, p.y, 1.0);
    ata += row * row.transpose();
    atz += row * p.z;
    ++used;
  }
  if (used < min_points) return false;
  const Eigen::LDLT<Eigen::Matrix3d> solver(ata);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::Vector3d solution = solver.solve(atz);
  if (!solution.allFinite()) return false;
  abc = solution;
  return true;
}

FloorPlane MountPlane(float sensor_height) {
  FloorPlane plane;
  plane.offset = sensor_height;
  return plane;
}

}  // namespace

FloorPlane EstimateFloor(const LidarCloud& cloud, float sensor_height, const GroundConfig& config) {
  if (config.model != GroundModel::kFittedPlane) return MountPlane(sensor_height);
  const float range2 = config.fit_range * config.fit_range;
  Eigen::Vector3d abc(0.0, 0.0, -sensor_height);
  for (const float band : std::array<float, 4>{config.fit_band, 0.12f, 0.06f, 0.04f}) {
    if (!FitPlane(cloud, range2, band, config.min_fit_points, abc)) {
      return MountPlane(sensor_height);
    }
  }
  const double norm = std::sqrt(abc.x() * abc.x() + abc.y() * abc.y() + 1.0);
  const double tilt_deg = std::acos(1.0 / norm) * 180.0 / M_PI;
  if (tilt_deg > config.max_tilt_deg || std::abs(abc.z() + sensor_height) > config.fit_band) {
    return MountPlane(sensor_height);
  }
  FloorPlane plane;
  plane.normal = Eigen::Vector3d(-abc.x() / norm, -abc.y() / norm, 1.0 / norm).cast<float>();
  plane.offset = static_cast<float>(-abc.z() / norm);
  plane.fitted = true;
  return plane;
}

ClusterIndices PointsAboveGround(const LidarCloud& cloud, float sensor_height, float z_min,
                                 float z_max, const GroundConfig& config) {
  return PointsAboveGround(cloud, EstimateFloor(cloud, sensor_height, config), z_min, z_max,
                           config);
}

ClusterIndices PointsAboveGround(const LidarCloud& cloud, const FloorPlane& floor, float z_min,
                                 float z_max, const GroundConfig& config) {
  ClusterIndices kept;
  kept.reserve(cloud.size());
  if (config.model == GroundModel::kPassThrough) {
    for (size_t k = 0; k < cloud.size(); ++k) {
      if (cloud[k].z >= z_min && cloud[k].z <= z_max) kept.push_back(static_cast<int>(k));
    }
    return kept;
  }
  for (size_t k = 0; k < cloud.size(); ++k) {
    if (cloud[k].z <= z_max && floor.HeightOf(cloud[k]) >= config.margin) {
      kept.push_back(static_cast<int>(k));
    }
  }
  return kept;
}

}  // namespace cleanmap::perception

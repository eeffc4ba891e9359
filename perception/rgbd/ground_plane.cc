#include "perception/rgbd/ground_plane.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace cleanmap::perception {
namespace {

struct Hypothesis {
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  float offset = 0;
  int inliers = -1;
};

int CountInliers(std::span<const Eigen::Vector3f> sample, const Eigen::Vector3f& n, float offset,
                 float distance) {
  int count = 0;
  for (const Eigen::Vector3f& p : sample) count += std::abs(n.dot(p) + offset) <= distance;
  return count;
}

Hypothesis Ransac(std::span<const Eigen::Vector3f> sample, const GroundPlaneConfig& config) {
  const Eigen::Vector3f up = config.up.normalized().cast<float>();
  const auto min_cos = static_cast<float>(std::cos(config.max_tilt_deg * M_PI / 180.0));
  std::mt19937 rng(config.seed);
  std::uniform_int_distribution<size_t> pick(0, sample.size() - 1);
  Hypothesis best;
  for (int it = 0; it < config.iterations; ++it) {
    const Eigen::Vector3f a = sample[pick(rng)], b = sample[pick(rng)], c = sample[pick(rng)];
    Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-6f) continue;  // collinear or repeated
    n.normalize();
    if (n.dot(up) < 0) n = -n;
    if (n.dot(up) < min_cos) continue;
    const float offset = -n.dot(a);
    const int count = CountInliers(sample, n, offset, static_cast<float>(config.distance));
    if (count > best.inliers) best = {n, offset, count};
  }
  return best;
}

// The least-squares plane of the hypothesis' inliers: the normal is the direction of least
// spread. Three points leave the plane tilted by their noise; a thousand do not.
CameraFloor Refine(std::span<const Eigen::Vector3f> sample, const Hypothesis& h,
                   const GroundPlaneConfig& config) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  int n = 0;
  for (const Eigen::Vector3f& p : sample) {
    if (std::abs(h.normal.dot(p) + h.offset) > config.distance) continue;
    const Eigen::Vector3d q = p.cast<double>();
    mean += q;
    scatter += q * q.transpose();
    ++n;
  }
  mean /= n;
  scatter = scatter / n - mean * mean.transpose();
  Eigen::Vector3d normal =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
  if (normal.dot(config.up) < 0) normal = -normal;
  return {normal, -normal.dot(mean)};
}

}  // namespace

bool MayBeFloor(const Eigen::Vector3f& p, const GroundPlaneConfig& config) {
  return config.up.normalized().cast<float>().dot(p) < -config.below_camera;
}

std::optional<CameraFloor> FitGroundPlane(std::span<const Eigen::Vector3f> sample,
                                          const GroundPlaneConfig& config) {
  if (!(config.distance > 0) || config.iterations < 1 || config.up.norm() == 0) {
    throw std::invalid_argument("GroundPlaneConfig: distance, iterations and up must be set");
  }
  if (sample.size() < 3) return std::nullopt;
  const Hypothesis best = Ransac(sample, config);
  if (best.inliers < 3 || best.inliers < config.min_share * static_cast<double>(sample.size())) {
    return std::nullopt;
  }
  const CameraFloor plane = Refine(sample, best, config);
  const double cos_tilt = plane.normal.dot(config.up.normalized());
  if (cos_tilt < std::cos(config.max_tilt_deg * M_PI / 180.0)) return std::nullopt;
  if (plane.offset < config.below_camera) return std::nullopt;
  return plane;
}

}  // namespace cleanmap::perception

// Bayesian filters for one person: state [x, vx, y, vy] in the map frame (m, m/s), a constant
// velocity motion model driven by white-noise acceleration, and observations that are either
// cartesian (x, y in the map frame) or polar (range, bearing from a sensor at a known pose).
// Three interchangeable filters: an extended Kalman filter (exact Kalman for cartesian
// observations), an unscented Kalman filter (the default, as in the reference tracker) and a SIR
// particle filter.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <random>

namespace cleanmap::perception {

using TrackState = Eigen::Vector4d;  // x, vx, y, vy
using TrackCovariance = Eigen::Matrix4d;

enum class ObservationModel { kCartesian, kPolar };

struct Observation {
  ObservationModel model = ObservationModel::kCartesian;
  Eigen::Vector2d z = Eigen::Vector2d::Zero();                 // (x, y) or (range, bearing)
  Eigen::Matrix2d noise = Eigen::Matrix2d::Identity() * 0.01;  // R, in z's units squared
  Eigen::Vector3d sensor = Eigen::Vector3d::Zero();  // polar: sensor x, y, yaw in the map frame
};

// The position an observation stands for in the map frame.
Eigen::Vector2d ObservedPosition(const Observation& o);

struct MotionConfig {
  double acceleration_noise = 1.5;  // m/s^2 (1 sigma) of the white-noise acceleration, per axis
};

enum class FilterKind { kUkf, kEkf, kParticle };

class TrackFilter {
 public:
  virtual ~TrackFilter() = default;
  // dt >= 0 seconds; dt = 0 leaves the state as it is.
  virtual void Predict(double dt) = 0;
  // Innovation and its covariance S for an observation (for gating and association).
  virtual void Innovation(const Observation& o, Eigen::Vector2d* nu, Eigen::Matrix2d* s) const = 0;
  virtual void Update(const Observation& o) = 0;
  virtual TrackState mean() const = 0;
  virtual TrackCovariance covariance() const = 0;
};

// A filter started at `state` with covariance `covariance`. `seed` makes particle filters
// deterministic.
std::unique_ptr<TrackFilter> MakeFilter(FilterKind kind, const MotionConfig& motion,
                                        const TrackState& state, const TrackCovariance& covariance,
                                        int particles = 300, unsigned seed = 1);

// Squared Mahalanobis distance of an innovation.
double Mahalanobis2(const Eigen::Vector2d& nu, const Eigen::Matrix2d& s);

}  // namespace cleanmap::perception

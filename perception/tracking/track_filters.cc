#include "perception/tracking/track_filters.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "geometry/frames.h"

namespace cleanmap::perception {
namespace {

Eigen::Matrix4d Transition(double dt) {
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 1) = dt;
  f(2, 3) = dt;
  return f;
}

// Discrete white-noise acceleration: per axis q * [dt^4/4, dt^3/2; dt^3/2, dt^2].
Eigen::Matrix4d ProcessNoise(double dt, double sigma_a) {
  const double q = sigma_a * sigma_a;
  Eigen::Matrix2d block;
  block << std::pow(dt, 4) / 4, std::pow(dt, 3) / 2, std::pow(dt, 3) / 2, dt * dt;
  Eigen::Matrix4d out = Eigen::Matrix4d::Zero();
  out.block<2, 2>(0, 0) = q * block;
  out.block<2, 2>(2, 2) = q * block;
  return out;
}

// h(state) for an observation model.
Eigen::Vector2d Measure(const TrackState& s, const Observation& o) {
  if (o.model == ObservationModel::kCartesian) return {s(0), s(2)};
  const double dx = s(0) - o.sensor(0), dy = s(2) - o.sensor(1);
  return {std::hypot(dx, dy), geometry::WrapAngle(std::atan2(dy, dx) - o.sensor(2))};
}

// Residual z - h with the bearing wrapped.
Eigen::Vector2d Residual(const Eigen::Vector2d& z, const Eigen::Vector2d& h, const Observation& o) {
  Eigen::Vector2d r = z - h;
  if (o.model == ObservationModel::kPolar) r(1) = geometry::WrapAngle(r(1));
  return r;
}

Eigen::Matrix<double, 2, 4> Jacobian(const TrackState& s, const Observation& o) {
  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  if (o.model == ObservationModel::kCartesian) {
    h(0, 0) = 1;
    h(1, 2) = 1;
    return h;
  }
  const double dx = s(0) - o.sensor(0), dy = s(2) - o.sensor(1);
  const double r2 = std::max(dx * dx + dy * dy, 1e-9), r = std::sqrt(r2);
  h(0, 0) = dx / r;
  h(0, 2) = dy / r;
  h(1, 0) = -dy / r2;
  h(1, 2) = dx / r2;
  return h;
}

TrackCovariance Symmetric(const TrackCovariance& p) { return 0.5 * (p + p.transpose()); }

// The Kalman prediction through the linear constant-velocity model. Shared by EKF and UKF: the
// unscented transform of a linear model is exact, so the UKF needs no sigma points here.
void PredictLinear(double dt, const MotionConfig& m, TrackState* x, TrackCovariance* p) {
  if (!(dt > 0)) return;
  const Eigen::Matrix4d f = Transition(dt);
  *x = f * *x;
  *p = Symmetric(f * *p * f.transpose() + ProcessNoise(dt, m.acceleration_noise));
}

class Ekf final : public TrackFilter {
 public:
  Ekf(const MotionConfig& m, const TrackState& x, const TrackCovariance& p) : m_(m), x_(x), p_(p) {}
  void Predict(double dt) override { PredictLinear(dt, m_, &x_, &p_); }
  void Innovation(const Observation& o, Eigen::Vector2d* nu, Eigen::Matrix2d* s) const override {
    const auto h = Jacobian(x_, o);
    *nu = Residual(o.z, Measure(x_, o), o);
    *s = h * p_ * h.transpose() + o.noise;
  }
  void Update(const Observation& o) override {
    Eigen::Vector2d nu;
    Eigen::Matrix2d s;
    Innovation(o, &nu, &s);
    const auto h = Jacobian(x_, o);
    const Eigen::Matrix<double, 4, 2> k = p_ * h.transpose() * s.inverse();
    x_ += k * nu;
    // Joseph form: stays symmetric positive definite under rounding.
    const Eigen::Matrix4d i_kh = Eigen::Matrix4d::Identity() - k * h;
    p_ = Symmetric(i_kh * p_ * i_kh.transpose() + k * o.noise * k.transpose());
  }
  TrackState mean() const override { return x_; }
  TrackCovariance covariance() const override { return p_; }

 private:
  MotionConfig m_;
  TrackState x_;
  TrackCovariance p_;
};

class Ukf final : public TrackFilter {
 public:
  Ukf(const MotionConfig& m, const TrackState& x, const TrackCovariance& p) : m_(m), x_(x), p_(p) {
    // Merwe's scaled sigma points with alpha = 1, beta = 2, kappa = 0: weights stay positive-ish
    // and the spread is the covariance itself, well suited to n = 4.
    const double n = 4, alpha = 1.0, beta = 2.0, kappa = 0.0;
    lambda_ = alpha * alpha * (n + kappa) - n;
    wm_.assign(9, 1.0 / (2 * (n + lambda_)));
    wc_ = wm_;
    wm_[0] = lambda_ / (n + lambda_);
    wc_[0] = wm_[0] + (1 - alpha * alpha + beta);
  }
  void Predict(double dt) override { PredictLinear(dt, m_, &x_, &p_); }
  void Innovation(const Observation& o, Eigen::Vector2d* nu, Eigen::Matrix2d* s) const override {
    std::vector<TrackState> sigma;
    std::vector<Eigen::Vector2d> z;
    Eigen::Vector2d z_mean;
    Eigen::Matrix<double, 4, 2> cross;
    Transform(o, &sigma, &z, &z_mean, s, &cross);
    *nu = Residual(o.z, z_mean, o);
  }
  void Update(const Observation& o) override {
    std::vector<TrackState> sigma;
    std::vector<Eigen::Vector2d> z;
    Eigen::Vector2d z_mean;
    Eigen::Matrix2d s;
    Eigen::Matrix<double, 4, 2> cross;
    Transform(o, &sigma, &z, &z_mean, &s, &cross);
    const Eigen::Matrix<double, 4, 2> k = cross * s.inverse();
    x_ += k * Residual(o.z, z_mean, o);
    p_ = Symmetric(p_ - k * s * k.transpose());
  }
  TrackState mean() const override { return x_; }
  TrackCovariance covariance() const override { return p_; }

 private:
  void Transform(const Observation& o, std::vector<TrackState>* sigma,
                 std::vector<Eigen::Vector2d>* z, Eigen::Vector2d* z_mean, Eigen::Matrix2d* s,
                 Eigen::Matrix<double, 4, 2>* cross) const {
    Eigen::LLT<Eigen::Matrix4d> llt((4 + lambda_) * p_);
    const Eigen::Matrix4d root = llt.matrixL();
    sigma->assign(1, x_);
    for (int k = 0; k < 4; ++k) {
      sigma->push_back(x_ + root.col(k));
      sigma->push_back(x_ - root.col(k));
    }
    z->clear();
    const Eigen::Vector2d centre = Measure(x_, o);
    *z_mean = Eigen::Vector2d::Zero();
    for (size_t k = 0; k < sigma->size(); ++k) {
      // Measured relative to the centre so that bearings average without wrapping trouble.
      z->push_back(centre + Residual(Measure((*sigma)[k], o), centre, o));
      *z_mean += wm_[k] * z->back();
    }
    *s = o.noise;
    cross->setZero();
    for (size_t k = 0; k < sigma->size(); ++k) {
      const Eigen::Vector2d dz = (*z)[k] - *z_mean;
      *s += wc_[k] * dz * dz.transpose();
      *cross += wc_[k] * ((*sigma)[k] - x_) * dz.transpose();
    }
  }

  MotionConfig m_;
  TrackState x_;
  TrackCovariance p_;
  double lambda_ = 0;
  std::vector<double> wm_, wc_;
};

class ParticleFilter final : public TrackFilter {
 public:
  ParticleFilter(const MotionConfig& m, const TrackState& x, const TrackCovariance& p, int n,
                 unsigned seed)
      : m_(m),
        rng_(seed),
        particles_(static_cast<size_t>(n)),
        weights_(static_cast<size_t>(n), 1.0 / n) {
    Eigen::LLT<Eigen::Matrix4d> llt(p);
    const Eigen::Matrix4d root = llt.matrixL();
    for (auto& particle : particles_) particle = x + root * Gaussian4();
  }
  void Predict(double dt) override {
    if (!(dt > 0)) return;
    const Eigen::Matrix4d f = Transition(dt);
    std::normal_distribution<double> a(0.0, m_.acceleration_noise);
    for (auto& s : particles_) {
      const double ax = a(rng_), ay = a(rng_);
      s = f * s;
      s(0) += 0.5 * ax * dt * dt;
      s(1) += ax * dt;
      s(2) += 0.5 * ay * dt * dt;
      s(3) += ay * dt;
    }
  }
  void Innovation(const Observation& o, Eigen::Vector2d* nu, Eigen::Matrix2d* s) const override {
    // Moment-matched predicted measurement, as for the Kalman filters.
    const TrackState x = mean();
    const Eigen::Vector2d centre = Measure(x, o);
    Eigen::Vector2d z_mean = Eigen::Vector2d::Zero();
    std::vector<Eigen::Vector2d> z(particles_.size());
    for (size_t k = 0; k < particles_.size(); ++k) {
      z[k] = centre + Residual(Measure(particles_[k], o), centre, o);
      z_mean += weights_[k] * z[k];
    }
    *s = o.noise;
    for (size_t k = 0; k < particles_.size(); ++k) {
      const Eigen::Vector2d dz = z[k] - z_mean;
      *s += weights_[k] * dz * dz.transpose();
    }
    *nu = Residual(o.z, z_mean, o);
  }
  void Update(const Observation& o) override {
    const Eigen::Matrix2d inverse = o.noise.inverse();
    double total = 0;
    for (size_t k = 0; k < particles_.size(); ++k) {
      const Eigen::Vector2d r = Residual(o.z, Measure(particles_[k], o), o);
      weights_[k] *= std::exp(-0.5 * r.dot(inverse * r));
      total += weights_[k];
    }
    if (!(total > 1e-300)) {  // every particle far off: restart uniform rather than divide by 0
      std::fill(weights_.begin(), weights_.end(), 1.0 / static_cast<double>(weights_.size()));
      return;
    }
    for (double& w : weights_) w /= total;
    double effective = 0;
    for (double w : weights_) effective += w * w;
    if (1.0 / effective < 0.5 * static_cast<double>(weights_.size())) Resample();
  }
  TrackState mean() const override {
    TrackState x = TrackState::Zero();
    for (size_t k = 0; k < particles_.size(); ++k) x += weights_[k] * particles_[k];
    return x;
  }
  TrackCovariance covariance() const override {
    const TrackState x = mean();
    TrackCovariance p = TrackCovariance::Zero();
    for (size_t k = 0; k < particles_.size(); ++k) {
      const TrackState d = particles_[k] - x;
      p += weights_[k] * d * d.transpose();
    }
    return p;
  }

 private:
  Eigen::Vector4d Gaussian4() {
    std::normal_distribution<double> g(0.0, 1.0);
    return {g(rng_), g(rng_), g(rng_), g(rng_)};
  }
  void Resample() {  // systematic resampling
    const size_t n = particles_.size();
    std::uniform_real_distribution<double> u(0.0, 1.0 / static_cast<double>(n));
    const double start = u(rng_);
    std::vector<TrackState> next(n);
    double cumulative = weights_[0];
    size_t i = 0;
    for (size_t k = 0; k < n; ++k) {
      const double target = start + static_cast<double>(k) / static_cast<double>(n);
      while (target > cumulative && i + 1 < n) cumulative += weights_[++i];
      next[k] = particles_[i];
    }
    particles_ = std::move(next);
    std::fill(weights_.begin(), weights_.end(), 1.0 / static_cast<double>(n));
  }

  MotionConfig m_;
  std::mt19937 rng_;
  std::vector<TrackState> particles_;
  std::vector<double> weights_;
};

}  // namespace

Eigen::Vector2d ObservedPosition(const Observation& o) {
  if (o.model == ObservationModel::kCartesian) return o.z;
  const double a = o.sensor(2) + o.z(1);
  return {o.sensor(0) + o.z(0) * std::cos(a), o.sensor(1) + o.z(0) * std::sin(a)};
}

double Mahalanobis2(const Eigen::Vector2d& nu, const Eigen::Matrix2d& s) {
  return nu.dot(s.inverse() * nu);
}

std::unique_ptr<TrackFilter> MakeFilter(FilterKind kind, const MotionConfig& motion,
                                        const TrackState& state, const TrackCovariance& covariance,
                                        int particles, unsigned seed) {
  switch (kind) {
    case FilterKind::kEkf:
      return std::make_unique<Ekf>(motion, state, covariance);
    case FilterKind::kParticle:
      return std::make_unique<ParticleFilter>(motion, state, covariance, particles, seed);
    case FilterKind::kUkf:
      break;
  }
  return std::make_unique<Ukf>(motion, state, covariance);
}

}  // namespace cleanmap::perception

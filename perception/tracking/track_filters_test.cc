#include "perception/tracking/track_filters.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

namespace cleanmap::perception {
namespace {

class TrackFiltersTest : public ::testing::TestWithParam<FilterKind> {};

// A person walking at (1.2, -0.5) m/s, seen at 10 Hz.
TEST_P(TrackFiltersTest, ConvergesOnAConstantVelocityWalker) {
  for (ObservationModel model : {ObservationModel::kCartesian, ObservationModel::kPolar}) {
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 1.0);
    TrackCovariance p0 = TrackCovariance::Identity();
    auto f = MakeFilter(GetParam(), MotionConfig{}, TrackState(2, 0, 3, 0), p0, 500, 7);
    const Eigen::Vector3d sensor(-1.0, -2.0, 0.3);
    Eigen::Vector2d truth(2, 3);
    const Eigen::Vector2d velocity(1.2, -0.5);
    for (int k = 1; k <= 80; ++k) {
      truth += 0.1 * velocity;
      f->Predict(0.1);
      Observation o;
      o.model = model;
      o.sensor = sensor;
      if (model == ObservationModel::kCartesian) {
        o.noise = Eigen::Matrix2d::Identity() * 0.05 * 0.05;
        o.z = truth + 0.05 * Eigen::Vector2d(noise(rng), noise(rng));
      } else {
        o.noise = Eigen::Vector2d(0.05 * 0.05, 0.01 * 0.01).asDiagonal();
        const Eigen::Vector2d d = truth - sensor.head<2>();
        o.z = Eigen::Vector2d(d.norm() + 0.05 * noise(rng),
                              std::atan2(d.y(), d.x()) - sensor(2) + 0.01 * noise(rng));
      }
      f->Update(o);
    }
    const TrackState x = f->mean();
    EXPECT_NEAR(x(0), truth.x(), 0.1) << int(model);
    EXPECT_NEAR(x(2), truth.y(), 0.1) << int(model);
    EXPECT_NEAR(x(1), velocity.x(), 0.25) << int(model);
    EXPECT_NEAR(x(3), velocity.y(), 0.25) << int(model);
    const TrackCovariance p = f->covariance();
    EXPECT_TRUE(p.isApprox(p.transpose(), 1e-9));
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<TrackCovariance>(p).eigenvalues().minCoeff(), 0.0);
    EXPECT_LT(p(0, 0) + p(2, 2), 0.05);
  }
}

TEST_P(TrackFiltersTest, ZeroTimeStepAndGatingDistances) {
  auto f = MakeFilter(GetParam(), MotionConfig{}, TrackState(0, 1, 0, 0),
                      TrackCovariance::Identity() * 0.04, 500, 1);
  const TrackState before = f->mean();
  f->Predict(0.0);
  EXPECT_TRUE(f->mean().isApprox(before, 1e-12));
  Observation near, far;
  near.z = {0.05, 0.0};
  far.z = {5.0, 5.0};
  Eigen::Vector2d nu;
  Eigen::Matrix2d s;
  f->Innovation(near, &nu, &s);
  const double d_near = Mahalanobis2(nu, s);
  f->Innovation(far, &nu, &s);
  EXPECT_LT(d_near, 1.0);
  EXPECT_GT(Mahalanobis2(nu, s), 100.0);
}

INSTANTIATE_TEST_SUITE_P(AllFilters, TrackFiltersTest,
                         ::testing::Values(FilterKind::kUkf, FilterKind::kEkf,
                                           FilterKind::kParticle),
                         [](const auto& test_info) {
                           return test_info.param == FilterKind::kUkf   ? std::string("Ukf")
                                  : test_info.param == FilterKind::kEkf ? std::string("Ekf")
                                                                        : std::string("Particle");
                         });

}  // namespace
}  // namespace cleanmap::perception

#include "perception/floor/diagonal_gmm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>
#include <random>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

struct Blob {
  double weight, mx, my, sx, sy;
};

std::vector<double> Draw(const std::vector<Blob>& blobs, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> pick(0.0, 1.0);
  std::vector<double> samples;
  for (int i = 0; i < n; ++i) {
    double u = pick(rng);
    size_t k = 0;
    while (k + 1 < blobs.size() && u > blobs[k].weight) u -= blobs[k++].weight;
    samples.push_back(blobs[k].mx + blobs[k].sx * unit(rng));
    samples.push_back(blobs[k].my + blobs[k].sy * unit(rng));
  }
  return samples;
}

double MeanLogLikelihood(const DiagonalGmm& m, const std::vector<double>& samples) {
  double sum = 0;
  for (size_t i = 0; i < samples.size(); i += 2) sum += m.LogDensity(&samples[i]);
  return sum / static_cast<double>(samples.size() / 2);
}

const std::vector<Blob> kThree = {
    {0.6, 0.0, 0.0, 0.3, 0.2}, {0.3, 3.0, 1.0, 0.2, 0.4}, {0.1, -2.0, 4.0, 0.5, 0.3}};

// The whole-image scoring in single precision is the per-point Surprise, for more points than
// one chunk holds and a count that is not a multiple of it.
TEST(DiagonalGmmTest, SurpriseOfPlanesIsSurpriseOfEachPoint) {
  const auto samples = Draw(kThree, 1500, 4);
  const DiagonalGmm m = DiagonalGmm::Fit(samples, 2, {3, 20, 1e-6});
  const size_t n = samples.size() / 2;
  std::vector<float> planes(2 * n), out(n);
  for (size_t i = 0; i < n; ++i) {
    planes[i] = static_cast<float>(samples[2 * i]);
    planes[n + i] = static_cast<float>(samples[2 * i + 1]);
  }
  m.SurpriseOfPlanes(planes.data(), n, out.data());
  for (size_t i = 0; i < n; ++i) {
    const double x[2] = {planes[i], planes[n + i]};
    const double expected = m.Surprise(x);
    ASSERT_NEAR(out[i], expected, 1e-4 * std::max(1.0, std::abs(expected))) << "point " << i;
  }
}

TEST(DiagonalGmmTest, RecoversSeparatedComponents) {
  const auto samples = Draw(kThree, 6000, 1);
  const DiagonalGmm m = DiagonalGmm::Fit(samples, 2, {3, 30, 1e-6});
  ASSERT_EQ(m.components(), 3);
  for (const Blob& b : kThree) {
    int best = 0;
    const double x[2] = {b.mx, b.my};
    m.LogDensityOfBest(x, &best);
    EXPECT_NEAR(m.weight(best), b.weight, 0.03);
    EXPECT_NEAR(m.mean(best, 0), b.mx, 0.05);
    EXPECT_NEAR(m.mean(best, 1), b.my, 0.05);
    EXPECT_NEAR(std::sqrt(m.variance(best, 0)), b.sx, 0.05);
    EXPECT_NEAR(std::sqrt(m.variance(best, 1)), b.sy, 0.05);
  }
  // The density without exponentials is the mixture's up to log K, and never above it.
  for (size_t i = 0; i < 200; i += 2) {
    const double full = m.LogDensity(&samples[i]), best = m.LogDensityOfBest(&samples[i]);
    EXPECT_LE(best, full + 1e-12);
    EXPECT_GE(best, full - std::log(3.0) - 1e-12);
  }
}

// OpenCV's EM with diagonal covariances on the same data, from the same start, reaches the same
// mixture.
TEST(DiagonalGmmTest, AgreesWithOpenCvEm) {
  const auto samples = Draw(kThree, 4000, 2);
  const DiagonalGmm ours = DiagonalGmm::Fit(samples, 2, {3, 40, 1e-6});
  cv::Mat data(static_cast<int>(samples.size() / 2), 2, CV_64F);
  for (int r = 0; r < data.rows; ++r) {
    data.at<double>(r, 0) = samples[2 * static_cast<size_t>(r)];
    data.at<double>(r, 1) = samples[2 * static_cast<size_t>(r) + 1];
  }
  cv::Ptr<cv::ml::EM> em = cv::ml::EM::create();
  em->setClustersNumber(3);
  em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_DIAGONAL);
  em->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT, 40, 0));
  ASSERT_TRUE(em->trainEM(data));
  const cv::Mat means = em->getMeans(), weights = em->getWeights();
  std::vector<cv::Mat> covs;
  em->getCovs(covs);
  double opencv_ll = 0;
  for (int r = 0; r < data.rows; ++r) opencv_ll += em->predict2(data.row(r), cv::noArray())[0];
  opencv_ll /= data.rows;
  std::cout << "mean log-likelihood: ours " << MeanLogLikelihood(ours, samples) << ", OpenCV "
            << opencv_ll << "\n";
  EXPECT_NEAR(MeanLogLikelihood(ours, samples), opencv_ll, 0.01);
  for (int k = 0; k < 3; ++k) {
    const double x[2] = {means.at<double>(k, 0), means.at<double>(k, 1)};
    int best = 0;
    ours.LogDensityOfBest(x, &best);
    EXPECT_NEAR(ours.mean(best, 0), x[0], 0.02);
    EXPECT_NEAR(ours.mean(best, 1), x[1], 0.02);
    EXPECT_NEAR(ours.weight(best), weights.at<double>(0, k), 0.01);
    EXPECT_NEAR(ours.variance(best, 0), covs[static_cast<size_t>(k)].at<double>(0, 0), 0.01);
  }
}

// An EM step is the mixture of its own statistics; statistics of more samples add.
TEST(DiagonalGmmTest, StatisticsAreOneEmStepAndAdd) {
  const auto samples = Draw(kThree, 3000, 3);
  const DiagonalGmm m = DiagonalGmm::Fit(samples, 2, {3, 5, 1e-6});
  const DiagonalGmm stepped = DiagonalGmm::FromStatistics(m.Statistics(samples), 1e-6);
  const DiagonalGmm fitted = DiagonalGmm::Fit(samples, 2, {3, 6, 1e-6});
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(stepped.mean(k, 0), fitted.mean(k, 0), 1e-9);
    EXPECT_NEAR(stepped.weight(k), fitted.weight(k), 1e-9);
  }
  const std::vector<double> first(samples.begin(), samples.begin() + 2000);
  const std::vector<double> rest(samples.begin() + 2000, samples.end());
  const GmmStatistics whole = m.Statistics(samples), a = m.Statistics(first),
                      b = m.Statistics(rest);
  for (size_t k = 0; k < whole.count.size(); ++k) {
    EXPECT_NEAR(whole.count[k], a.count[k] + b.count[k], 1e-6);
    EXPECT_NEAR(whole.sum[2 * k], a.sum[2 * k] + b.sum[2 * k], 1e-6);
  }
}

TEST(DiagonalGmmTest, BadInputIsAClearError) {
  EXPECT_THROW(DiagonalGmm::Fit({1, 2, 3}, 2, {}), InvalidInput);               // not whole rows
  EXPECT_THROW(DiagonalGmm::Fit({1, 2, 3, 4}, 2, {3, 5, 1e-4}), InvalidInput);  // too few
  EXPECT_THROW(DiagonalGmm::Fit({1, 2, 3, 4}, 2, {0, 5, 1e-4}), InvalidInput);
  // Identical samples: the variance floor keeps every component finite.
  const DiagonalGmm m = DiagonalGmm::Fit(std::vector<double>(200, 1.0), 2, {2, 5, 1e-4});
  const double x[2] = {1.0, 1.0};
  EXPECT_TRUE(std::isfinite(m.LogDensity(x)));
}

}  // namespace
}  // namespace cleanmap::perception

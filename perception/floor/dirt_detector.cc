#include "perception/floor/dirt_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "common/errors.h"

namespace cleanmap::perception {

void ValidateDirtDetectorConfig(const DirtDetectorConfig& c) {
  if (c.block_px < 4 || c.step_px < 1 || c.block_px % c.step_px != 0) {
    throw InvalidInput("dirt blocks must be >= 4 px, a whole number of steps");
  }
  if (!(c.min_floor_fraction > 0 && c.min_floor_fraction <= 1)) {
    throw InvalidInput("dirt min_floor_fraction must be within (0, 1]");
  }
  if (c.components < 1 || c.components > 10) throw InvalidInput("dirt components must be 1..10");
  if (c.training_blocks < 10 || c.em_iterations < 1 || c.min_blocks < c.components * 5) {
    throw InvalidInput(
        "dirt training needs >= 10 blocks, >= 1 iteration, min_blocks >= 5 per component");
  }
  if (!std::isfinite(c.threshold)) throw InvalidInput("dirt threshold must be finite");
}

DirtResult DetectDirt(const ColorImage& color, const MaskImage& floor,
                      const DirtDetectorConfig& c) {
  ValidateDirtDetectorConfig(c);
  if (color.empty()) throw InvalidInput("the colour image is empty");
  if (floor.width != color.width || floor.height != color.height) {
    throw InvalidInput("the floor mask must have the colour image's size");
  }
  const int w = color.width, h = color.height;
  DirtResult out;
  out.mask = MaskImage(w, h);
  out.pixel_score = Image<float, 1>(w, h, DirtResult::kNoScore);
  if (w < c.block_px || h < c.block_px) return out;

  const cv::Mat rgb(h, w, CV_8UC3, const_cast<uint8_t*>(color.data.data()));
  cv::Mat lab;
  cv::cvtColor(rgb, lab, cv::COLOR_RGB2Lab);
  cv::GaussianBlur(lab, lab, cv::Size(5, 5), c.blur_sigma_px);
  // Per cell of step x step pixels: the sums of the gradient magnitude and its square per
  // channel, and the number of floor pixels. A block is a square of cells, so its statistics
  // are sums of cell sums: no full-size gradient or integral images are needed.
  const int step = c.step_px, cells_x = w / step, cells_y = h / step;
  std::vector<std::array<double, 6>> cell_sums(static_cast<size_t>(cells_x) * cells_y,
                                               std::array<double, 6>{});
  std::vector<int> cell_floor(static_cast<size_t>(cells_x) * cells_y, 0);
  // Per row: the 3x3 Sobel magnitude of every channel into a row buffer (a plain loop the
  // compiler vectorises; edge pixels take their inner neighbour), then into the cells.
  const int row_values = 3 * w;
  std::vector<float> magnitude(static_cast<size_t>(row_values), 0.0f);
  for (int y = 0; y < cells_y * step; ++y) {
    const uint8_t* up = lab.ptr<uint8_t>(std::max(0, y - 1));
    const uint8_t* mid = lab.ptr<uint8_t>(y);
    const uint8_t* down = lab.ptr<uint8_t>(std::min(h - 1, y + 1));
    for (int e = 3; e < row_values - 3; ++e) {
      const float gx = static_cast<float>((up[e + 3] + 2 * mid[e + 3] + down[e + 3]) -
                                          (up[e - 3] + 2 * mid[e - 3] + down[e - 3]));
      const float gy = static_cast<float>((down[e - 3] + 2 * down[e] + down[e + 3]) -
                                          (up[e - 3] + 2 * up[e] + up[e + 3]));
      magnitude[static_cast<size_t>(e)] = std::sqrt(gx * gx + gy * gy);
    }
    for (int ch = 0; ch < 3; ++ch) {
      magnitude[static_cast<size_t>(ch)] = magnitude[static_cast<size_t>(3 + ch)];
      magnitude[static_cast<size_t>(row_values - 3 + ch)] =
          magnitude[static_cast<size_t>(row_values - 6 + ch)];
    }
    const uint8_t* on_floor = floor.Row(y);
    const size_t row = static_cast<size_t>(y / step) * cells_x;
    for (int cx = 0; cx < cells_x; ++cx) {
      auto& sums = cell_sums[row + static_cast<size_t>(cx)];
      int on = 0;
      for (int x = cx * step; x < (cx + 1) * step; ++x) {
        for (int ch = 0; ch < 3; ++ch) {
          const float g = magnitude[static_cast<size_t>(3 * x + ch)];
          sums[2 * ch] += g;
          sums[2 * ch + 1] += g * g;
        }
        on += on_floor[x] != 0;
      }
      cell_floor[row + static_cast<size_t>(cx)] += on;
    }
  }
  const int span = c.block_px / step;  // cells per block side
  const double n = static_cast<double>(c.block_px) * c.block_px;
  std::vector<std::array<double, 6>> features;  // mean, std per channel
  for (int cy = 0; cy + span <= cells_y; ++cy) {
    for (int cx = 0; cx + span <= cells_x; ++cx) {
      int on = 0;
      std::array<double, 6> sum{};
      for (int j = 0; j < span; ++j) {
        for (int i = 0; i < span; ++i) {
          const size_t k = static_cast<size_t>(cy + j) * cells_x + static_cast<size_t>(cx + i);
          on += cell_floor[k];
          for (int q = 0; q < 6; ++q) sum[q] += cell_sums[k][q];
        }
      }
      if (on < c.min_floor_fraction * n) continue;
      std::array<double, 6> f;
      for (int ch = 0; ch < 3; ++ch) {
        const double mean = sum[2 * ch] / n;
        f[2 * ch] = mean;
        f[2 * ch + 1] = std::sqrt(std::max(0.0, sum[2 * ch + 1] / n - mean * mean));
      }
      features.push_back(f);
      out.blocks.push_back({cx * step, cy * step, 0.0, false});
    }
  }
  if (static_cast<int>(out.blocks.size()) < c.min_blocks) {
    out.blocks.clear();
    return out;
  }
  out.decided = true;
  const size_t count = features.size();
  const size_t train = std::min(count, static_cast<size_t>(c.training_blocks));
  std::vector<double> scores(count, 0.0);
  for (int ch = 0; ch < 3; ++ch) {
    cv::Mat samples(static_cast<int>(train), 2, CV_64F);
    for (size_t k = 0; k < train; ++k) {
      const size_t from = k * count / train;  // an even spread over the image
      samples.at<double>(static_cast<int>(k), 0) = features[from][2 * ch];
      samples.at<double>(static_cast<int>(k), 1) = features[from][2 * ch + 1];
    }
    // Started from the data's quantiles (E-step first) instead of k-means: deterministic, and
    // k-means would cost more than the rest of the pipeline.
    std::vector<std::pair<double, int>> order;
    for (int k = 0; k < samples.rows; ++k) order.emplace_back(samples.at<double>(k, 0), k);
    std::sort(order.begin(), order.end());
    cv::Scalar mean, stddev;
    cv::Mat means(c.components, 2, CV_64F), weights(1, c.components, CV_64F);
    std::vector<cv::Mat> covs;
    for (int m = 0; m < c.components; ++m) {
      const int row =
          order[static_cast<size_t>((2 * m + 1) * samples.rows / (2 * c.components))].second;
      samples.row(row).copyTo(means.row(m));
      weights.at<double>(0, m) = 1.0 / c.components;
    }
    for (int d = 0; d < 2; ++d) {
      cv::meanStdDev(samples.col(d), mean, stddev);
      if (d == 0) covs.assign(static_cast<size_t>(c.components), cv::Mat::zeros(2, 2, CV_64F));
      for (auto& cov : covs) {
        if (d == 0) cov = cv::Mat::zeros(2, 2, CV_64F);
        cov.at<double>(d, d) = std::max(1e-6, stddev[0] * stddev[0] / c.components);
      }
    }
    cv::Ptr<cv::ml::EM> em = cv::ml::EM::create();
    em->setClustersNumber(c.components);
    em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_DIAGONAL);
    em->setTermCriteria(
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, c.em_iterations, 1e-3));
    if (!em->trainE(samples, means, covs, weights)) {
      throw std::runtime_error("dirt mixture training failed");
    }
    // The mixture's log-density of every block, evaluated directly (predict2 per sample is slow).
    const cv::Mat mu = em->getMeans(), mix_weights = em->getWeights();
    std::vector<cv::Mat> sigma;
    em->getCovs(sigma);
    struct Component {
      double log_weight, m0, m1, inv0, inv1, log_norm;
    };
    std::vector<Component> mixture;
    for (int m = 0; m < c.components; ++m) {
      const double v0 = std::max(1e-9, sigma[static_cast<size_t>(m)].at<double>(0, 0));
      const double v1 = std::max(1e-9, sigma[static_cast<size_t>(m)].at<double>(1, 1));
      mixture.push_back({std::log(std::max(1e-300, mix_weights.at<double>(0, m))),
                         mu.at<double>(m, 0), mu.at<double>(m, 1), 1.0 / v0, 1.0 / v1,
                         -std::log(2 * M_PI) - 0.5 * std::log(v0 * v1)});
    }
    for (size_t k = 0; k < count; ++k) {
      const double x0 = features[k][2 * ch], x1 = features[k][2 * ch + 1];
      double best = -1e300;
      std::vector<double> terms(mixture.size());
      for (size_t m = 0; m < mixture.size(); ++m) {
        const Component& q = mixture[m];
        const double d0 = x0 - q.m0, d1 = x1 - q.m1;
        terms[m] = q.log_weight + q.log_norm - 0.5 * (d0 * d0 * q.inv0 + d1 * d1 * q.inv1);
        best = std::max(best, terms[m]);
      }
      double sum = 0;
      for (double t : terms) sum += std::exp(t - best);
      scores[k] -= best + std::log(sum);
    }
  }
  // Scores and decisions per cell (the highest of the blocks covering it), then per pixel.
  std::vector<float> cell_score(cell_floor.size(), DirtResult::kNoScore);
  std::vector<uint8_t> cell_dirty(cell_floor.size(), 0);
  for (size_t k = 0; k < count; ++k) {
    DirtBlock& block = out.blocks[k];
    block.score = std::isfinite(scores[k]) ? scores[k] : 1e6;
    block.dirty = block.score > c.threshold;
    for (int j = 0; j < span; ++j) {
      for (int i = 0; i < span; ++i) {
        const size_t cell = static_cast<size_t>(block.y / step + j) * cells_x +
                            static_cast<size_t>(block.x / step + i);
        cell_score[cell] = std::max(cell_score[cell], static_cast<float>(block.score));
        cell_dirty[cell] |= block.dirty;
      }
    }
  }
  for (int y = 0; y < cells_y * step; ++y) {
    const uint8_t* on_floor = floor.Row(y);
    float* score_row = out.pixel_score.Row(y);
    uint8_t* mask_row = out.mask.Row(y);
    const size_t row = static_cast<size_t>(y / step) * cells_x;
    for (int x = 0; x < cells_x * step; ++x) {
      if (on_floor[x] == 0) continue;
      const size_t cell = row + static_cast<size_t>(x / step);
      score_row[x] = cell_score[cell];
      mask_row[x] = cell_dirty[cell] ? 255 : 0;
    }
  }
  return out;
}

}  // namespace cleanmap::perception

#include "perception/floor/dirt_detector.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "common/errors.h"

namespace cleanmap::perception {

void ValidateDirtDetectorConfig(const DirtDetectorConfig& c) {
  if (c.block_px < 4 || c.step_px < 1 || c.step_px > c.block_px) {
    throw InvalidInput("dirt blocks must be >= 4 px with a step of 1..block px");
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
  cv::Mat channels[3];
  cv::split(lab, channels);
  cv::Mat sums[3], squares[3];
  for (int ch = 0; ch < 3; ++ch) {
    cv::Mat gx, gy, magnitude;
    cv::Sobel(channels[ch], gx, CV_32F, 1, 0, 3);
    cv::Sobel(channels[ch], gy, CV_32F, 0, 1, 3);
    cv::magnitude(gx, gy, magnitude);
    cv::integral(magnitude, sums[ch], squares[ch], CV_64F, CV_64F);
  }
  const cv::Mat floor_mat(h, w, CV_8U, const_cast<uint8_t*>(floor.data.data()));
  cv::Mat floor_count;
  cv::integral(floor_mat / 255, floor_count, CV_32S);

  const auto box = [](const cv::Mat& integral, int x, int y, int b) {
    return integral.at<double>(y + b, x + b) - integral.at<double>(y, x + b) -
           integral.at<double>(y + b, x) + integral.at<double>(y, x);
  };
  const double n = static_cast<double>(c.block_px) * c.block_px;
  std::vector<std::array<double, 6>> features;  // mean, std per channel
  for (int y = 0; y + c.block_px <= h; y += c.step_px) {
    for (int x = 0; x + c.block_px <= w; x += c.step_px) {
      const int b = c.block_px;
      const int on_floor = floor_count.at<int>(y + b, x + b) - floor_count.at<int>(y, x + b) -
                           floor_count.at<int>(y + b, x) + floor_count.at<int>(y, x);
      if (on_floor < c.min_floor_fraction * n) continue;
      std::array<double, 6> f;
      for (int ch = 0; ch < 3; ++ch) {
        const double mean = box(sums[ch], x, y, b) / n;
        const double var = std::max(0.0, box(squares[ch], x, y, b) / n - mean * mean);
        f[2 * ch] = mean;
        f[2 * ch + 1] = std::sqrt(var);
      }
      features.push_back(f);
      out.blocks.push_back({x, y, 0.0, false});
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
    cv::Ptr<cv::ml::EM> em = cv::ml::EM::create();
    em->setClustersNumber(c.components);
    em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_DIAGONAL);
    em->setTermCriteria(
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, c.em_iterations, 1e-3));
    if (!em->trainEM(samples)) throw std::runtime_error("dirt mixture training failed");
    cv::Mat one(1, 2, CV_64F);
    for (size_t k = 0; k < count; ++k) {
      one.at<double>(0, 0) = features[k][2 * ch];
      one.at<double>(0, 1) = features[k][2 * ch + 1];
      const cv::Vec2d r = em->predict2(one, cv::noArray());
      scores[k] -= r[0];
    }
  }
  for (size_t k = 0; k < count; ++k) {
    DirtBlock& block = out.blocks[k];
    block.score = std::isfinite(scores[k]) ? scores[k] : 1e6;
    block.dirty = block.score > c.threshold;
    const float s = static_cast<float>(block.score);
    for (int y = block.y; y < block.y + c.block_px; ++y) {
      for (int x = block.x; x < block.x + c.block_px; ++x) {
        if (floor.At(x, y) == 0) continue;
        float& p = out.pixel_score.At(x, y);
        p = std::max(p, s);
        if (block.dirty) out.mask.At(x, y) = 255;
      }
    }
  }
  return out;
}

}  // namespace cleanmap::perception

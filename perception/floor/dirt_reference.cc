// The FLOBOT reference dirt detector (dirt_detector.h): block gradient statistics and one
// mixture per Lab channel, learnt from the frame itself.
#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "perception/floor/diagonal_gmm.h"
#include "perception/floor/dirt_detector.h"

namespace cleanmap::perception {

namespace {

// Per cell of step x step pixels: the sums of the gradient magnitude and its square per channel,
// and the number of floor pixels. A block is a square of cells, so its statistics are sums of cell
// sums: no full-size gradient or integral images are needed.
struct CellGrid {
  int step = 0, cells_x = 0, cells_y = 0;
  std::vector<std::array<double, 6>> sums;
  std::vector<int> floor_pixels;

  size_t Index(int cx, int cy) const {
    return static_cast<size_t>(cy) * cells_x + static_cast<size_t>(cx);
  }
};

// Per row: the 3x3 Sobel magnitude of every channel into a row buffer (a plain loop the compiler
// vectorises; edge pixels take their inner neighbour), then into the cells.
CellGrid GradientCells(const cv::Mat& lab, const MaskImage& floor, int step) {
  const int w = lab.cols, h = lab.rows;
  CellGrid g;
  g.step = step;
  g.cells_x = w / step;
  g.cells_y = h / step;
  g.sums.assign(static_cast<size_t>(g.cells_x) * g.cells_y, std::array<double, 6>{});
  g.floor_pixels.assign(g.sums.size(), 0);
  const int row_values = 3 * w;
  std::vector<float> magnitude(static_cast<size_t>(row_values), 0.0f);
  for (int y = 0; y < g.cells_y * step; ++y) {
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
    for (int cx = 0; cx < g.cells_x; ++cx) {
      auto& sums = g.sums[g.Index(cx, y / step)];
      int on = 0;
      for (int x = cx * step; x < (cx + 1) * step; ++x) {
        for (int ch = 0; ch < 3; ++ch) {
          const float v = magnitude[static_cast<size_t>(3 * x + ch)];
          sums[2 * ch] += v;
          sums[2 * ch + 1] += v * v;
        }
        on += on_floor[x] != 0;
      }
      g.floor_pixels[g.Index(cx, y / step)] += on;
    }
  }
  return g;
}

// The mean and standard deviation of the gradient per channel of every block that is floor
// enough; the blocks go to out->blocks in the same order.
std::vector<std::array<double, 6>> BlockFeatures(const CellGrid& g, const DirtDetectorConfig& c,
                                                 DirtResult* out) {
  const int span = c.block_px / g.step;  // cells per block side
  const double n = static_cast<double>(c.block_px) * c.block_px;
  std::vector<std::array<double, 6>> features;
  for (int cy = 0; cy + span <= g.cells_y; ++cy) {
    for (int cx = 0; cx + span <= g.cells_x; ++cx) {
      int on = 0;
      std::array<double, 6> sum{};
      for (int j = 0; j < span; ++j) {
        for (int i = 0; i < span; ++i) {
          const size_t k = g.Index(cx + i, cy + j);
          on += g.floor_pixels[k];
          for (int q = 0; q < 6; ++q) sum[q] += g.sums[k][q];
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
      out->blocks.push_back({cx * g.step, cy * g.step, 0.0, false});
    }
  }
  return features;
}

// A diagonal GMM of one channel's (mean, std) over an even spread of the blocks, started from the
// data's quantiles (E-step first) instead of k-means: deterministic, and k-means would cost more
// than the rest of the pipeline.
DiagonalGmm TrainChannelMixture(const std::vector<std::array<double, 6>>& features, int ch,
                                const DirtDetectorConfig& c) {
  const size_t count = features.size();
  const size_t train = std::min(count, static_cast<size_t>(c.training_blocks));
  std::vector<double> samples;
  samples.reserve(2 * train);
  for (size_t k = 0; k < train; ++k) {
    const size_t from = k * count / train;
    samples.push_back(features[from][2 * ch]);
    samples.push_back(features[from][2 * ch + 1]);
  }
  return DiagonalGmm::Fit(samples, 2, {c.components, c.em_iterations, 1e-6});
}

// Adds the negative log-density of every block under the channel's mixture to its score.
void AddChannelScores(const DiagonalGmm& mixture,
                      const std::vector<std::array<double, 6>>& features, int ch,
                      std::vector<double>& scores) {
  for (size_t k = 0; k < features.size(); ++k) {
    const double x[2] = {features[k][2 * ch], features[k][2 * ch + 1]};
    scores[k] -= mixture.LogDensity(x);
  }
}

// Scores and decisions per cell (the highest of the blocks covering it), then per floor pixel.
void PaintBlocks(const CellGrid& g, const MaskImage& floor, const std::vector<double>& scores,
                 const DirtDetectorConfig& c, DirtResult* out) {
  const int span = c.block_px / g.step;
  std::vector<float> cell_score(g.floor_pixels.size(), DirtResult::kNoScore);
  std::vector<uint8_t> cell_dirty(g.floor_pixels.size(), 0);
  for (size_t k = 0; k < scores.size(); ++k) {
    DirtBlock& block = out->blocks[k];
    block.score = std::isfinite(scores[k]) ? scores[k] : 1e6;
    block.dirty = block.score > c.threshold;
    for (int j = 0; j < span; ++j) {
      for (int i = 0; i < span; ++i) {
        const size_t cell = g.Index(block.x / g.step + i, block.y / g.step + j);
        cell_score[cell] = std::max(cell_score[cell], static_cast<float>(block.score));
        cell_dirty[cell] |= block.dirty;
      }
    }
  }
  for (int y = 0; y < g.cells_y * g.step; ++y) {
    const uint8_t* on_floor = floor.Row(y);
    float* score_row = out->pixel_score.Row(y);
    uint8_t* mask_row = out->mask.Row(y);
    for (int x = 0; x < g.cells_x * g.step; ++x) {
      if (on_floor[x] == 0) continue;
      const size_t cell = g.Index(x / g.step, y / g.step);
      score_row[x] = cell_score[cell];
      mask_row[x] = cell_dirty[cell] ? 255 : 0;
    }
  }
}

}  // namespace

DirtResult DetectDirtReference(const ColorImage& color, const MaskImage& floor,
                               const DirtDetectorConfig& c) {
  const int w = color.width, h = color.height;
  DirtResult out;
  out.mask = MaskImage(w, h);
  out.pixel_score = Image<float, 1>(w, h, DirtResult::kNoScore);
  if (w < c.block_px || h < c.block_px) return out;
  const cv::Mat rgb(h, w, CV_8UC3, const_cast<uint8_t*>(color.data.data()));
  cv::Mat lab;
  cv::cvtColor(rgb, lab, cv::COLOR_RGB2Lab);
  cv::GaussianBlur(lab, lab, cv::Size(5, 5), c.blur_sigma_px);
  const CellGrid cells = GradientCells(lab, floor, c.step_px);
  const auto features = BlockFeatures(cells, c, &out);
  if (static_cast<int>(out.blocks.size()) < c.min_blocks) {
    out.blocks.clear();
    return out;
  }
  out.decided = true;
  std::vector<double> scores(features.size(), 0.0);
  for (int ch = 0; ch < 3; ++ch) {
    AddChannelScores(TrainChannelMixture(features, ch, c), features, ch, scores);
  }
  PaintBlocks(cells, floor, scores, c, &out);
  return out;
}

}  // namespace cleanmap::perception

#include "perception/floor/floor_appearance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "common/errors.h"

namespace cleanmap::perception {

void ValidateFloorAppearanceConfig(const FloorAppearanceConfig& c) {
  if (c.window_px < 3 || c.window_px > 101) throw InvalidInput("dirt window_px must be 3..101");
  if (!(c.chroma_scale > 0) || c.glare_level < 1 || c.glare_level > 255 || c.glare_margin_px < 0 ||
      c.glare_margin_px > 20) {
    throw InvalidInput("dirt chroma_scale > 0, glare_level 1..255, glare_margin_px 0..20");
  }
  if (c.training_samples < 50 || c.mixture.components < 1 || c.mixture.components > 12 ||
      c.mixture.iterations < 1 || !(c.mixture.min_variance > 0)) {
    throw InvalidInput("dirt training needs >= 50 samples and 1..12 components");
  }
  if (!(c.memory_frames >= 1) || !std::isfinite(c.learn_below_nats) ||
      !(c.relearn_fraction > 0 && c.relearn_fraction <= 1)) {
    throw InvalidInput(
        "dirt memory_frames >= 1, a finite learn_below_nats, relearn_fraction (0, 1]");
  }
}

namespace {

// Per half-resolution pixel: floor (its 2 x 2 block wholly on the floor), glare (a channel of
// the block at or above the glare level), log intensity into dimension 0 and chromaticity into
// 1 and 2. Offsets keep dark pixels' chromaticity from exploding with their noise.
void HalveIntoFeatures(const ColorImage& color, const MaskImage& floor,
                       const FloorAppearanceConfig& c, AppearanceFeatures* f,
                       std::vector<uint8_t>* on_floor) {
  const int w = f->width;
  // log(sum + 24) and 1 / (sum + 24) of every 2 x 2 block's channel sum, computed once for the
  // process.
  static const std::vector<float> log_of = [] {
    std::vector<float> table(3 * 4 * 255 + 1);
    for (size_t t = 0; t < table.size(); ++t) table[t] = std::log(static_cast<float>(t) + 24.0f);
    return table;
  }();
  static const std::vector<float> inverse_of = [] {
    std::vector<float> table(3 * 4 * 255 + 1);
    for (size_t t = 0; t < table.size(); ++t) table[t] = 1.0f / (static_cast<float>(t) + 24.0f);
    return table;
  }();
  const auto chroma = static_cast<float>(c.chroma_scale);
  // Locals: a byte store may alias anything, and would make every iteration reload these.
  const int glare_level = c.glare_level;
  uint8_t *glare = f->glare.data(), *whole_block = on_floor->data();
  float* values = f->values.data();
  const float *log_table = log_of.data(), *inverse_table = inverse_of.data();
  for (int y = 0; y < f->height; ++y) {
    const uint8_t* c0 = color.Row(2 * y);
    const uint8_t* c1 = color.Row(2 * y + 1);
    const uint8_t* f0 = floor.Row(2 * y);
    const uint8_t* f1 = floor.Row(2 * y + 1);
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const int a = 6 * x;
      int sum[3], top = 0;
      for (int ch = 0; ch < 3; ++ch) {
        const int p0 = c0[a + ch], p1 = c0[a + 3 + ch], p2 = c1[a + ch], p3 = c1[a + 3 + ch];
        sum[ch] = p0 + p1 + p2 + p3;
        top = std::max(top, std::max(std::max(p0, p1), std::max(p2, p3)));
      }
      const int whole = (f0[2 * x] != 0) & (f0[2 * x + 1] != 0) & (f1[2 * x] != 0) &
                        (f1[2 * x + 1] != 0);  // no branches: floor edges are everywhere
      whole_block[i] = static_cast<uint8_t>(whole);
      glare[i] = static_cast<uint8_t>(whole & (top >= glare_level));
      const int total = sum[0] + sum[1] + sum[2];
      const float inverse = inverse_table[total];
      float* v = &values[i * kAppearanceDims];
      v[0] = log_table[total];
      v[1] = chroma * (static_cast<float>(sum[0]) + 8.0f) * inverse;
      v[2] = chroma * (static_cast<float>(sum[1]) + 8.0f) * inverse;
    }
  }
}

// Glare grows by `margin` pixels (a square neighbourhood): the soft rim of a reflection is
// neither the floor's colour nor dirt.
void GrowGlare(int w, int h, int margin, std::vector<uint8_t>& glare_pixels) {
  if (margin == 0) return;
  std::vector<uint8_t> row_pixels(glare_pixels.size(), 0);
  uint8_t *glare = glare_pixels.data(), *rows = row_pixels.data();  // byte stores alias vectors
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!glare[static_cast<size_t>(y) * w + x]) continue;
      for (int dx = std::max(0, x - margin); dx <= std::min(w - 1, x + margin); ++dx) {
        rows[static_cast<size_t>(y) * w + dx] = 1;
      }
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!rows[static_cast<size_t>(y) * w + x]) continue;
      for (int dy = std::max(0, y - margin); dy <= std::min(h - 1, y + margin); ++dy) {
        glare[static_cast<size_t>(dy) * w + x] = 1;
      }
    }
  }
}

// Texture into dimension 3: the square root of the log-intensity gradient (central
// differences), so grain and speckle are the floor's and a liquid's smooth film is not.
void AddTexture(const FloorAppearanceConfig& c, AppearanceFeatures* f) {
  const size_t w = static_cast<size_t>(f->width), h = static_cast<size_t>(f->height);
  const size_t d = kAppearanceDims;
  const auto scale = static_cast<float>(c.texture_scale);
  // Dimension 0 gathered into a plane first, so that the gradients and roots run in SIMD.
  std::vector<float> plane(w * h), texture(w);
  for (size_t i = 0; i < w * h; ++i) plane[i] = f->values[i * d];
  for (size_t y = 1; y + 1 < h; ++y) {
    const float *above = &plane[(y - 1) * w], *row = &plane[y * w], *below = &plane[(y + 1) * w];
    for (size_t x = 1; x + 1 < w; ++x) {
      const float gx = row[x + 1] - row[x - 1], gy = below[x] - above[x];
      texture[x] = scale * std::sqrt(std::sqrt(gx * gx + gy * gy));
    }
    for (size_t x = 1; x + 1 < w; ++x) f->values[(y * w + x) * d + 3] = texture[x];
  }
}

// The sums of `value` and `weight` over a window of 2 r + 1 pixels along each of the rows y ..
// y + kRows - 1. Each row's running sum is a chain of dependent additions; interleaving rows
// lets the chains overlap, and each row's order of additions stays as it was.
template <int kRows>
void RowWindowSums(const std::vector<float>& value, const std::vector<float>& weight, int w, int y,
                   int r, std::vector<float>& row_sum, std::vector<float>& row_count) {
  double sum[kRows] = {}, count[kRows] = {};
  const size_t base = static_cast<size_t>(y) * w;
  auto at = [&](int k, int x) { return base + static_cast<size_t>(k) * w + x; };
  for (int x = 0; x < std::min(r, w); ++x) {
    for (int k = 0; k < kRows; ++k) sum[k] += value[at(k, x)], count[k] += weight[at(k, x)];
  }
  for (int x = 0; x < w; ++x) {
    const bool enters = x + r < w, leaves = x - r - 1 >= 0;
    for (int k = 0; k < kRows; ++k) {
      if (enters) sum[k] += value[at(k, x + r)], count[k] += weight[at(k, x + r)];
      if (leaves) sum[k] -= value[at(k, x - r - 1)], count[k] -= weight[at(k, x - r - 1)];
      row_sum[at(k, x)] = static_cast<float>(sum[k]);
      row_count[at(k, x)] = static_cast<float>(count[k]);
    }
  }
}

// Dimension 0 less its mean over the usable pixels of a window around each pixel: separable
// running sums, rows first, then a running sum of those over rows. The usable pixels' values and
// their count are laid out first so that the sums need no test per pixel.
void SubtractLocalMean(int window, AppearanceFeatures* f) {
  const int w = f->width, h = f->height, r = window / 2;
  const size_t d = kAppearanceDims, n = static_cast<size_t>(w) * h;
  std::vector<float> value(n), weight(n);
  for (size_t i = 0; i < n; ++i) {
    weight[i] = f->usable[i] ? 1.0f : 0.0f;
    value[i] = f->usable[i] ? f->values[i * d] : 0.0f;
  }
  std::vector<float> row_sum(n), row_count(n);
  int y0 = 0;
  for (; y0 + 4 <= h; y0 += 4) RowWindowSums<4>(value, weight, w, y0, r, row_sum, row_count);
  for (; y0 < h; ++y0) RowWindowSums<1>(value, weight, w, y0, r, row_sum, row_count);
  std::vector<double> sum(static_cast<size_t>(w), 0.0), count(sum.size(), 0.0);
  auto add_row = [&](int y, double sign) {
    if (y < 0 || y >= h) return;
    const float* rs = &row_sum[static_cast<size_t>(y) * w];
    const float* rc = &row_count[static_cast<size_t>(y) * w];
    for (int x = 0; x < w; ++x) sum[x] += sign * rs[x], count[x] += sign * rc[x];
  };
  for (int y = 0; y < r; ++y) add_row(y, 1);
  std::vector<float> mean(static_cast<size_t>(w));
  for (int y = 0; y < h; ++y) {
    add_row(y + r, 1), add_row(y - r - 1, -1);
    for (int x = 0; x < w; ++x) {  // in SIMD; a window without usable pixels subtracts nothing
      const auto m = static_cast<float>(sum[x] / std::max(count[x], 1.0));
      mean[x] = count[x] > 0.5 ? m : 0.0f;
    }
    float* row = &f->values[static_cast<size_t>(y) * w * d];
    for (int x = 0; x < w; ++x) row[static_cast<size_t>(x) * d] -= mean[x];
  }
}

}  // namespace

AppearanceFeatures ComputeAppearanceFeatures(const ColorImage& color, const MaskImage& floor,
                                             const FloorAppearanceConfig& c) {
  AppearanceFeatures f;
  f.width = color.width / 2;
  f.height = color.height / 2;
  const size_t n = static_cast<size_t>(f.width) * f.height;
  f.values.assign(n * kAppearanceDims, 0.0f);
  f.glare.assign(n, 0);
  f.usable.resize(n);
  std::vector<uint8_t> on_floor(n);
  HalveIntoFeatures(color, floor, c, &f, &on_floor);
  GrowGlare(f.width, f.height, c.glare_margin_px, f.glare);
  uint8_t *glare = f.glare.data(), *usable = f.usable.data();  // byte stores alias f's members
  for (size_t i = 0; i < n; ++i) {
    glare[i] = glare[i] & on_floor[i];
    usable[i] = on_floor[i] & (1 - glare[i]);
  }
  AddTexture(c, &f);
  SubtractLocalMean(c.window_px, &f);
  return f;
}

FloorAppearanceModel::FloorAppearanceModel(FloorAppearanceConfig config)
    : config_(std::move(config)) {
  ValidateFloorAppearanceConfig(config_);
}

std::vector<double> FloorAppearanceModel::Samples(const AppearanceFeatures& f,
                                                  const std::vector<float>* novelty) const {
  size_t usable = 0;
  for (uint8_t u : f.usable) usable += u;
  const size_t every = std::max<size_t>(1, usable / static_cast<size_t>(config_.training_samples));
  std::vector<double> samples;
  samples.reserve(static_cast<size_t>(config_.training_samples + 1) * kAppearanceDims);
  size_t countdown = 0;  // every `every`-th usable pixel
  for (size_t i = 0; i < f.usable.size(); ++i) {
    if (!f.usable[i]) continue;
    if (countdown-- != 0) continue;
    countdown = every - 1;
    if (novelty && (*novelty)[i] >= config_.learn_below_nats) continue;
    samples.insert(samples.end(), f.At(i), f.At(i) + kAppearanceDims);
  }
  return samples;
}

void FloorAppearanceModel::Restart(const AppearanceFeatures& f) {
  const std::vector<double> samples = Samples(f, nullptr);
  if (samples.size() < static_cast<size_t>(config_.mixture.components * 10 * kAppearanceDims)) {
    return;  // too little floor in view to learn from
  }
  model_ = DiagonalGmm::Fit(samples, kAppearanceDims, config_.mixture);
  KeepSpreadComponents(f);
  memory_ = model_.Statistics(samples);
  ++restarts_;
  ++frames_;
}

// Each usable pixel to its best component; per component, the regions of a 6 x 4 grid over the
// view where it holds at least half its overall share of the pixels. Components in fewer
// than `floor_spread` of the regions with floor are dropped.
void FloorAppearanceModel::KeepSpreadComponents(const AppearanceFeatures& f) {
  constexpr int kCols = 6, kRows = 4;
  const int k_count = model_.components();
  std::vector<double> pixels(static_cast<size_t>(kCols * kRows * (k_count + 1)), 0.0);
  auto at = [&](int region, int k) -> double& {
    return pixels[static_cast<size_t>(region * (k_count + 1) + k)];
  };
  for (int y = 0; y < f.height; y += 2) {
    for (int x = 0; x < f.width; x += 2) {
      const size_t i = static_cast<size_t>(y) * f.width + x;
      if (!f.usable[i]) continue;
      int best = 0;
      const double v[kAppearanceDims] = {f.At(i)[0], f.At(i)[1], f.At(i)[2], f.At(i)[3]};
      model_.LogDensityOfBest(v, &best);
      const int region = (y * kRows / f.height) * kCols + x * kCols / f.width;
      at(region, best) += 1, at(region, k_count) += 1;
    }
  }
  double total = 0;
  int floor_regions = 0;
  for (int r = 0; r < kCols * kRows; ++r) total += at(r, k_count);
  for (int r = 0; r < kCols * kRows; ++r) floor_regions += at(r, k_count) > 0.02 * total;
  GmmStatistics kept;
  kept.dims = kAppearanceDims;
  for (int k = 0; k < k_count; ++k) {
    double share = 0;
    for (int r = 0; r < kCols * kRows; ++r) share += at(r, k);
    share /= std::max(1.0, total);
    int present = 0;
    for (int r = 0; r < kCols * kRows; ++r) {
      present += at(r, k_count) > 0.02 * total && at(r, k) >= 0.5 * share * at(r, k_count);
    }
    if (share > 0 && present >= config_.floor_spread * floor_regions) {
      kept.count.push_back(model_.weight(k));
      for (int d = 0; d < kAppearanceDims; ++d) {
        const double m = model_.mean(k, d), v = model_.variance(k, d);
        kept.sum.push_back(model_.weight(k) * m);
        kept.sum_squares.push_back(model_.weight(k) * (v + m * m));
      }
    }
  }
  if (!kept.count.empty()) model_ = DiagonalGmm::FromStatistics(kept, config_.mixture.min_variance);
}

std::vector<float> FloorAppearanceModel::Score(const AppearanceFeatures& f) const {
  std::vector<float> novelty(f.usable.size(), 0.0f);
  if (model_.empty()) return novelty;
  // The usable pixels gathered into one plane per feature, scored together, scattered back.
  std::vector<uint32_t> index;
  index.reserve(f.usable.size());
  for (size_t i = 0; i < f.usable.size(); ++i) {
    if (f.usable[i]) index.push_back(static_cast<uint32_t>(i));
  }
  const size_t n = index.size();
  std::vector<float> planes(n * kAppearanceDims), surprise(n);
  for (size_t j = 0; j < n; ++j) {
    for (size_t d = 0; d < kAppearanceDims; ++d) planes[d * n + j] = f.At(index[j])[d];
  }
  model_.SurpriseOfPlanes(planes.data(), n, surprise.data());
  for (size_t j = 0; j < n; ++j) novelty[index[j]] = surprise[j];
  return novelty;
}

std::vector<float> FloorAppearanceModel::Novelty(const AppearanceFeatures& f) {
  if (model_.empty()) Restart(f);
  if (model_.empty()) return std::vector<float>(f.usable.size(), 0.0f);
  std::vector<float> novelty = Score(f);
  size_t usable = 0, novel = 0;
  for (size_t i = 0; i < novelty.size(); ++i) {
    usable += f.usable[i];
    novel += f.usable[i] && novelty[i] >= config_.learn_below_nats;
  }
  if (static_cast<double>(novel) > config_.relearn_fraction * static_cast<double>(usable)) {
    Restart(f);  // another floor: what was learnt no longer applies
    novelty = Score(f);
  }
  return novelty;
}

void FloorAppearanceModel::Learn(const AppearanceFeatures& f, const std::vector<float>& novelty,
                                 const std::vector<uint8_t>& pattern) {
  if (model_.empty()) return;
  const std::vector<double> samples = Samples(f, &novelty);
  if (samples.empty()) return;
  const GmmStatistics fresh = model_.Statistics(samples);
  const double keep = 1.0 - 1.0 / config_.memory_frames;
  for (size_t k = 0; k < memory_.count.size() && k < fresh.count.size(); ++k) {
    memory_.count[k] = keep * memory_.count[k] + fresh.count[k];
  }
  for (size_t q = 0; q < memory_.sum.size() && q < fresh.sum.size(); ++q) {
    memory_.sum[q] = keep * memory_.sum[q] + fresh.sum[q];
    memory_.sum_squares[q] = keep * memory_.sum_squares[q] + fresh.sum_squares[q];
  }
  if (!pattern.empty()) AddPatternComponent(f, pattern, samples.size() / kAppearanceDims);
  model_ = DiagonalGmm::FromStatistics(memory_, config_.mixture.min_variance);
  ++frames_;
}

// The pattern pixels (at the training samples' rate) as one more component, in place of the
// weakest once the mixture has its most components.
void FloorAppearanceModel::AddPatternComponent(const AppearanceFeatures& f,
                                               const std::vector<uint8_t>& pattern,
                                               size_t frame_samples) {
  size_t usable = 0, count = 0;
  for (uint8_t u : f.usable) usable += u;
  const size_t every = std::max<size_t>(1, usable / std::max<size_t>(1, frame_samples));
  std::vector<double> sum(kAppearanceDims, 0.0), sum_squares(kAppearanceDims, 0.0);
  size_t seen = 0;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (!pattern[i] || !f.usable[i] || seen++ % std::max<size_t>(1, every / 4) != 0) continue;
    ++count;
    for (int d = 0; d < kAppearanceDims; ++d) {
      sum[static_cast<size_t>(d)] += f.At(i)[d];
      sum_squares[static_cast<size_t>(d)] += f.At(i)[d] * f.At(i)[d];
    }
  }
  if (count < 10) return;
  // Sampled four times as densely as the floor (lines are thin); weighed as the floor's rate.
  const double weight = static_cast<double>(count) / 4.0;
  size_t slot = memory_.count.size();
  if (static_cast<int>(slot) >= config_.mixture.components + kPatternComponents) {
    slot = static_cast<size_t>(std::min_element(memory_.count.begin(), memory_.count.end()) -
                               memory_.count.begin());
  } else {
    memory_.count.push_back(0);
    memory_.sum.resize(memory_.sum.size() + kAppearanceDims);
    memory_.sum_squares.resize(memory_.sum_squares.size() + kAppearanceDims);
  }
  memory_.count[slot] = weight;
  for (size_t d = 0; d < kAppearanceDims; ++d) {
    memory_.sum[slot * kAppearanceDims + d] = weight * sum[d] / static_cast<double>(count);
    memory_.sum_squares[slot * kAppearanceDims + d] =
        weight * sum_squares[d] / static_cast<double>(count);
  }
}

}  // namespace cleanmap::perception

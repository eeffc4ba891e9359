#include "perception/floor/dirt_detector.h"

#include <algorithm>
#include <cmath>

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
  if (!std::isfinite(c.threshold) || !std::isfinite(c.novelty_threshold)) {
    throw InvalidInput("dirt thresholds must be finite");
  }
  if (c.min_floor_pixels < 100) throw InvalidInput("dirt min_floor_pixels must be >= 100");
  ValidateFloorAppearanceConfig(c.appearance);
}

namespace {

constexpr int kCellHalfPx = 4;  // blocks of the appearance detector: 4 x 4 half-res pixels

// The 3 x 3 mean of the novelty over usable pixels (single pixels of sensor noise do not count;
// a 1 cm crumb covers 2-3 half-resolution pixels at the camera's range).
std::vector<float> Smooth(const AppearanceFeatures& f, const std::vector<float>& novelty) {
  std::vector<float> out(novelty.size(), 0.0f);
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const size_t i = static_cast<size_t>(y) * f.width + x;
      if (!f.usable[i]) continue;
      float sum = 0;
      int n = 0;
      for (int dy = std::max(0, y - 1); dy <= std::min(f.height - 1, y + 1); ++dy) {
        for (int dx = std::max(0, x - 1); dx <= std::min(f.width - 1, x + 1); ++dx) {
          const size_t j = static_cast<size_t>(dy) * f.width + dx;
          if (f.usable[j]) sum += novelty[j], ++n;
        }
      }
      out[i] = sum / static_cast<float>(n);
    }
  }
  return out;
}

// Half-resolution scores to full-resolution pixels (each half pixel is 2 x 2 of them), the mask,
// and the 8 x 8 pixel blocks.
void Paint(const AppearanceFeatures& f, const std::vector<float>& score, double threshold,
           DirtResult* out) {
  const int cells_x = f.width / kCellHalfPx, cells_y = f.height / kCellHalfPx;
  std::vector<float> cell_score(static_cast<size_t>(cells_x) * cells_y, DirtResult::kNoScore);
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const size_t i = static_cast<size_t>(y) * f.width + x;
      if (f.glare[i]) out->glare_pixels += 4;
      if (!f.usable[i]) continue;
      const bool dirty = score[i] > threshold;
      for (int k = 0; k < 4; ++k) {
        const int u = 2 * x + (k & 1), v = 2 * y + (k >> 1);
        out->pixel_score.At(u, v) = score[i];
        out->mask.At(u, v) = dirty ? 255 : 0;
      }
      if (x / kCellHalfPx < cells_x && y / kCellHalfPx < cells_y) {
        float& c = cell_score[static_cast<size_t>(y / kCellHalfPx) * cells_x + x / kCellHalfPx];
        c = std::max(c, score[i]);
      }
    }
  }
  for (int cy = 0; cy < cells_y; ++cy) {
    for (int cx = 0; cx < cells_x; ++cx) {
      const float s = cell_score[static_cast<size_t>(cy) * cells_x + cx];
      if (s == DirtResult::kNoScore) continue;
      out->blocks.push_back({2 * kCellHalfPx * cx, 2 * kCellHalfPx * cy, s, s > threshold});
    }
  }
}

DirtResult DetectDirtByAppearance(const ColorImage& color, const MaskImage& floor,
                                  const DirtDetectorConfig& c, FloorAppearanceModel* memory) {
  DirtResult out;
  out.mask = MaskImage(color.width, color.height);
  out.pixel_score = Image<float, 1>(color.width, color.height, DirtResult::kNoScore);
  const AppearanceFeatures f = ComputeAppearanceFeatures(color, floor, c.appearance);
  size_t usable = 0;
  for (uint8_t u : f.usable) usable += u;
  if (4 * usable < static_cast<size_t>(c.min_floor_pixels)) return out;
  FloorAppearanceModel local(c.appearance);
  FloorAppearanceModel& model = memory ? *memory : local;
  const std::vector<float> novelty = model.ScoreAndLearn(f);
  if (model.empty()) return out;
  out.decided = true;
  Paint(f, Smooth(f, novelty), c.novelty_threshold, &out);
  return out;
}

}  // namespace

DirtResult DetectDirt(const ColorImage& color, const MaskImage& floor, const DirtDetectorConfig& c,
                      FloorAppearanceModel* memory) {
  ValidateDirtDetectorConfig(c);
  if (color.empty()) throw InvalidInput("the colour image is empty");
  if (floor.width != color.width || floor.height != color.height) {
    throw InvalidInput("the floor mask must have the colour image's size");
  }
  return c.reference ? DetectDirtReference(color, floor, c)
                     : DetectDirtByAppearance(color, floor, c, memory);
}

}  // namespace cleanmap::perception

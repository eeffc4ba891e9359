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
  if (c.line_min_length_px < 2 || !(c.line_max_width_px >= 0)) {
    throw InvalidInput("dirt line_min_length_px must be >= 2 and line_max_width_px >= 0");
  }
  ValidateFloorAppearanceConfig(c.appearance);
}

namespace {

constexpr int kCellHalfPx = 4;  // blocks of the appearance detector: 4 x 4 half-res pixels

// The 3 x 3 mean of the novelty over usable pixels (single pixels of sensor noise do not count;
// a 1 cm crumb covers 2-3 half-resolution pixels at the camera's range).
std::vector<float> Smooth(const AppearanceFeatures& f, const std::vector<float>& novelty) {
  const int w = f.width, h = f.height;
  const size_t n = novelty.size();
  // Separable 3 x 3 sums of the usable pixels' novelty and of their count: rows, then columns.
  std::vector<float> value(n), count(n), row_value(n), row_count(n);
  for (size_t i = 0; i < n; ++i) {
    count[i] = f.usable[i] ? 1.0f : 0.0f;
    value[i] = f.usable[i] ? novelty[i] : 0.0f;
  }
  for (int y = 0; y < h; ++y) {
    const size_t b = static_cast<size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const size_t l = b + std::max(0, x - 1), r = b + std::min(w - 1, x + 1), i = b + x;
      row_value[i] = value[i] + (l < i ? value[l] : 0.0f) + (r > i ? value[r] : 0.0f);
      row_count[i] = count[i] + (l < i ? count[l] : 0.0f) + (r > i ? count[r] : 0.0f);
    }
  }
  std::vector<float> out(n, 0.0f);
  for (int y = 0; y < h; ++y) {
    const size_t b = static_cast<size_t>(y) * w;
    const size_t up = y > 0 ? b - w : b, down = y + 1 < h ? b + w : b;
    for (int x = 0; x < w; ++x) {
      const size_t i = b + x;
      if (!f.usable[i]) continue;
      const float sum = row_value[i] + (up < b ? row_value[up + x] : 0.0f) +
                        (down > b ? row_value[down + x] : 0.0f);
      const float k = row_count[i] + (up < b ? row_count[up + x] : 0.0f) +
                      (down > b ? row_count[down + x] : 0.0f);
      out[i] = sum / k;
    }
  }
  return out;
}

// Of the pixels over the threshold, those in 8-connected pieces shaped like a line: longer than
// line_min_length_px (bounding-box diagonal), no wider on average than line_max_width_px (twice
// the area over the boundary) and filling under a tenth of the square on that diagonal (a disc
// fills 0.39 of it). Grout and joints the model has not met yet are lines; a
// spill or a crumb is not. Returns the line pixels; `dirty` keeps the rest.
std::vector<uint8_t> SplitOffLines(const AppearanceFeatures& f, const DirtDetectorConfig& c,
                                   std::vector<uint8_t>& dirty) {
  const int w = f.width, h = f.height;
  std::vector<uint8_t> lines(dirty.size(), 0);
  std::vector<int> label(dirty.size(), -1), members;
  int next = 0;
  for (size_t start = 0; start < dirty.size(); ++start) {
    if (!dirty[start] || label[start] >= 0) continue;
    members = {static_cast<int>(start)};
    label[start] = next;
    int boundary = 0, x0 = w, x1 = 0, y0 = h, y1 = 0;
    for (size_t m = 0; m < members.size(); ++m) {
      const int i = members[m], x = i % w, y = i / w;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      bool edge = false;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          const bool inside = nx >= 0 && nx < w && ny >= 0 && ny < h && dirty[ny * w + nx];
          if (!inside) {
            edge |= dx == 0 || dy == 0;
            continue;
          }
          if (label[ny * w + nx] < 0) label[ny * w + nx] = next, members.push_back(ny * w + nx);
        }
      }
      boundary += edge;
    }
    ++next;
    const double length = std::hypot(x1 - x0 + 1, y1 - y0 + 1);
    const double width = 2.0 * static_cast<double>(members.size()) / std::max(1, boundary);
    const double fill = static_cast<double>(members.size()) / (length * length);
    if (length >= c.line_min_length_px && width <= c.line_max_width_px && fill < 0.1) {
      for (int i : members) lines[static_cast<size_t>(i)] = 1, dirty[static_cast<size_t>(i)] = 0;
    }
  }
  return lines;
}

// Half-resolution scores to full-resolution pixels (each half pixel is 2 x 2 of them), the mask,
// and the 8 x 8 pixel blocks.
void Paint(const AppearanceFeatures& f, const std::vector<float>& score,
           const std::vector<uint8_t>& dirty, DirtResult* out) {
  const int cells_x = f.width / kCellHalfPx, cells_y = f.height / kCellHalfPx;
  std::vector<float> cell_score(static_cast<size_t>(cells_x) * cells_y, DirtResult::kNoScore);
  std::vector<uint8_t> cell_dirty(cell_score.size(), 0);
  // Locals: a byte store may alias anything, and would make every iteration reload these.
  const uint8_t *glare = f.glare.data(), *usable = f.usable.data(), *dirty_at = dirty.data();
  const float* score_at = score.data();
  float* cell_scores = cell_score.data();
  uint8_t* cell_dirties = cell_dirty.data();
  int glare_pixels = 0;
  for (int y = 0; y < f.height; ++y) {
    float* score0 = out->pixel_score.Row(2 * y);
    float* score1 = out->pixel_score.Row(2 * y + 1);
    uint8_t* mask0 = out->mask.Row(2 * y);
    uint8_t* mask1 = out->mask.Row(2 * y + 1);
    const bool in_cells = y / kCellHalfPx < cells_y;
    for (int x = 0; x < f.width; ++x) {
      const size_t i = static_cast<size_t>(y) * f.width + x;
      glare_pixels += 4 * glare[i];
      if (!usable[i]) continue;
      const float s = score_at[i];
      const uint8_t m = dirty_at[i] ? 255 : 0;
      score0[2 * x] = score0[2 * x + 1] = score1[2 * x] = score1[2 * x + 1] = s;
      mask0[2 * x] = mask0[2 * x + 1] = mask1[2 * x] = mask1[2 * x + 1] = m;
      if (in_cells && x / kCellHalfPx < cells_x) {
        const size_t cell = static_cast<size_t>(y / kCellHalfPx) * cells_x + x / kCellHalfPx;
        cell_scores[cell] = std::max(cell_scores[cell], s);
        cell_dirties[cell] |= dirty_at[i];
      }
    }
  }
  out->glare_pixels += glare_pixels;
  for (int cy = 0; cy < cells_y; ++cy) {
    for (int cx = 0; cx < cells_x; ++cx) {
      const size_t cell = static_cast<size_t>(cy) * cells_x + cx;
      if (cell_score[cell] == DirtResult::kNoScore) continue;
      out->blocks.push_back(
          {2 * kCellHalfPx * cx, 2 * kCellHalfPx * cy, cell_score[cell], cell_dirty[cell] != 0});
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
  const std::vector<float> novelty = model.Novelty(f);
  if (model.empty()) return out;
  out.decided = true;
  const std::vector<float> score = Smooth(f, novelty);
  std::vector<uint8_t> dirty(score.size(), 0);
  for (size_t i = 0; i < score.size(); ++i)
    dirty[i] = f.usable[i] && score[i] > c.novelty_threshold;
  const std::vector<uint8_t> lines = SplitOffLines(f, c, dirty);
  Paint(f, score, dirty, &out);
  model.Learn(f, novelty, lines);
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

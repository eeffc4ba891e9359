#include "perception/floor/dirt_detector.h"

#include <algorithm>
#include <cmath>
#include <utility>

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
  if (c.line_min_length_px < 2 || !(c.line_max_width_px >= 0) || !(c.dash_max_width_px >= 0) ||
      !(c.line_support_threshold <= c.novelty_threshold)) {
    throw InvalidInput(
        "dirt line_min_length_px must be >= 2, line_max_width_px and dash_max_width_px >= 0, "
        "line_support_threshold <= novelty_threshold");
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
    const float up_weight = up < b ? 1.0f : 0.0f, down_weight = down > b ? 1.0f : 0.0f;
    for (int x = 0; x < w; ++x) {  // without branches, in SIMD
      const size_t i = b + x;
      const float sum =
          row_value[i] + up_weight * row_value[up + x] + down_weight * row_value[down + x];
      const float k =
          row_count[i] + up_weight * row_count[up + x] + down_weight * row_count[down + x];
      out[i] = count[i] > 0 ? sum / std::max(k, 1.0f) : 0.0f;
    }
  }
  return out;
}

// The shape of an 8-connected piece of a mask: its area, the pixels with a 4-neighbour outside
// it, and its bounding box.
struct PieceShape {
  int area = 0, boundary = 0, x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  double Length() const { return std::hypot(x1 - x0 + 1, y1 - y0 + 1); }  // the box's diagonal
  double Width() const { return 2.0 * area / std::max(1, boundary); }     // mean thickness
  // Longer than min_length, no wider on average than max_width, and filling under a tenth of the
  // square on its diagonal (a disc fills 0.39 of it).
  bool IsLine(const DirtDetectorConfig& c) const {
    return Length() >= c.line_min_length_px && Width() <= c.line_max_width_px &&
           area < 0.1 * Length() * Length();
  }
  bool IsDash(const DirtDetectorConfig& c) const {
    const int w = x1 - x0 + 1, h = y1 - y0 + 1;
    return Width() <= c.dash_max_width_px && std::max(w, h) >= 2 * std::min(w, h);
  }
};

// The 8-connected piece of the pixels where in(i) holds that contains `seed` (w x h pixels): its
// pixel indices into `members`, each marked in `seen`, and its shape.
template <class Inside>
PieceShape FloodPiece(int w, int h, int seed, Inside in, std::vector<uint8_t>& seen,
                      std::vector<int>& members) {
  members.assign(1, seed);
  seen[static_cast<size_t>(seed)] = 1;
  PieceShape shape{0, 0, w, 0, h, 0};
  // Coordinates alongside the indices: a division per pixel costs more than the rest of its visit.
  std::vector<std::pair<int, int>> at = {{seed % w, seed / w}};
  for (size_t m = 0; m < members.size(); ++m) {
    const auto [x, y] = at[m];
    shape.x0 = std::min(shape.x0, x), shape.x1 = std::max(shape.x1, x);
    shape.y0 = std::min(shape.y0, y), shape.y1 = std::max(shape.y1, y);
    bool edge = false;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy, n = ny * w + nx;
        if (!(nx >= 0 && nx < w && ny >= 0 && ny < h && in(n))) {
          edge |= dx == 0 || dy == 0;
          continue;
        }
        if (seen[static_cast<size_t>(n)]) continue;
        seen[static_cast<size_t>(n)] = 1;
        members.push_back(n);
        at.emplace_back(nx, ny);
      }
    }
    shape.boundary += edge;
  }
  shape.area = static_cast<int>(members.size());
  return shape;
}

// Of the pixels over the threshold, those that are the floor's own joints: pieces shaped like a
// line, and dashes on a line of nearly novel pixels (DirtDetectorConfig). Grout and joints the
// model has not met yet are lines; a spill or a crumb is not. Returns the line pixels; `dirty`
// keeps the rest.
std::vector<uint8_t> SplitOffLines(const AppearanceFeatures& f, const std::vector<float>& score,
                                   const DirtDetectorConfig& c, std::vector<uint8_t>& dirty) {
  const int w = f.width, h = f.height;
  const auto n = static_cast<int>(dirty.size());
  std::vector<uint8_t> lines(dirty.size(), 0), seen(dirty.size(), 0), support_seen(seen);
  // Per pixel of a support piece already flooded: 1 the piece is line-shaped, 2 it is not. Only
  // the pieces holding a dash are flooded: most frames have none.
  std::vector<uint8_t> support_line(dirty.size(), 0);
  auto is_dirty = [&](int i) { return dirty[static_cast<size_t>(i)] != 0; };
  auto supports = [&](int i) {
    return f.usable[static_cast<size_t>(i)] &&
           score[static_cast<size_t>(i)] > c.line_support_threshold;
  };
  std::vector<int> members, support_members;
  for (int start = 0; start < n; ++start) {
    if (!dirty[static_cast<size_t>(start)] || seen[static_cast<size_t>(start)]) continue;
    const PieceShape shape = FloodPiece(w, h, start, is_dirty, seen, members);
    bool joint = shape.IsLine(c);
    if (!joint && shape.IsDash(c)) {
      uint8_t& verdict = support_line[static_cast<size_t>(start)];
      if (verdict == 0) {  // a dirty pixel is a support pixel: its piece holds the dash
        const uint8_t line =
            FloodPiece(w, h, start, supports, support_seen, support_members).IsLine(c) ? 1 : 2;
        for (int i : support_members) support_line[static_cast<size_t>(i)] = line;
      }
      joint = verdict == 1;
    }
    if (joint) {
      for (int i : members) lines[static_cast<size_t>(i)] = 1;
    }
  }
  for (size_t i = 0; i < dirty.size(); ++i) dirty[i] = static_cast<uint8_t>(dirty[i] & !lines[i]);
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
  const std::vector<uint8_t> lines = SplitOffLines(f, score, c, dirty);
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

#include "api/heatmap_png.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "api/png_writer.h"
#include "common/errors.h"

namespace cleanmap::api {

using geometry::CellIndex;
using geometry::GridGeometry;
using geometry::kCellsPerTile;

namespace {

// Palette index 0 is transparent (unknown cells); 1..255 are OpenCV's viridis, resampled to
// 255 levels. Built once.
const std::vector<PaletteEntry>& ViridisPalette() {
  static const std::vector<PaletteEntry> palette = [] {
    cv::Mat ramp(1, 255, CV_8UC1);
    for (int k = 0; k < 255; ++k) {
      ramp.at<uint8_t>(0, k) = static_cast<uint8_t>(std::lround(k * 255.0 / 254.0));
    }
    cv::Mat bgr;
    cv::applyColorMap(ramp, bgr, cv::COLORMAP_VIRIDIS);
    std::vector<PaletteEntry> p(256);
    p[0] = {0, 0, 0, 0};
    for (int k = 0; k < 255; ++k) {
      const cv::Vec3b v = bgr.at<cv::Vec3b>(0, k);
      p[static_cast<size_t>(k) + 1] = {v[2], v[1], v[0], 255};
    }
    return p;
  }();
  return palette;
}

constexpr size_t kPercentileSample = 1 << 14;

}  // namespace

Heatmap RenderHeatmap(const maps::TiledLayer& layer, const GridGeometry& /*geometry*/,
                      const HeatmapOptions& options) {
  if (options.scale < 1 || options.scale > 32) {
    throw InvalidInput("scale must be between 1 and 32 pixels per cell");
  }
  // Pass 1: extent, range and count of the known cells.
  CellIndex lo{std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::max()};
  CellIndex hi{std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::min()};
  double data_min = std::numeric_limits<double>::infinity(), data_max = -data_min;
  Heatmap out;
  for (const auto& [t, tile] : layer.tiles()) {
    for (int k = 0; k < kCellsPerTile; ++k) {
      const double v = tile[k];
      if (std::isnan(v)) continue;
      const CellIndex c = GridGeometry::CellAt(t, k);
      lo = {std::min(lo.i, c.i), std::min(lo.j, c.j)};
      hi = {std::max(hi.i, c.i), std::max(hi.j, c.j)};
      data_min = std::min(data_min, v);
      data_max = std::max(data_max, v);
      ++out.known_cells;
    }
  }
  if (out.known_cells == 0) {
    lo = hi = {0, 0};
    data_min = 0.0;
    data_max = 1.0;
  }
  out.min_cell = lo;
  // In 64 bits before narrowing: a layer may span (nearly) the whole int32 cell range.
  const int64_t width = int64_t{hi.i} - lo.i + 1, height = int64_t{hi.j} - lo.j + 1;
  const int64_t side_limit = options.max_pixels / options.scale;
  if (width > side_limit || height > side_limit ||
      width * height * options.scale * options.scale > options.max_pixels) {
    throw InvalidInput("heatmap would be " + std::to_string(width) + "x" + std::to_string(height) +
                       " cells at scale " + std::to_string(options.scale) + ", over the " +
                       std::to_string(options.max_pixels) + "-pixel limit");
  }
  out.width_cells = static_cast<int>(width);
  out.height_cells = static_cast<int>(height);
  out.value_min = options.value_min.value_or(std::min(0.0, data_min));
  if (options.value_max) {
    out.value_max = *options.value_max;
  } else if (out.known_cells > 0) {
    // The 99th percentile, from an evenly strided sample of at most 16k known values: exact for
    // small layers, and within a hair of exact for large ones at a fraction of the cost.
    const size_t stride =
        std::max<size_t>(1, static_cast<size_t>(out.known_cells) / kPercentileSample);
    std::vector<double> sample;
    sample.reserve(kPercentileSample + 1);
    size_t seen = 0;
    for (const auto& [t, tile] : layer.tiles()) {
      for (double v : tile) {
        if (!std::isnan(v) && seen++ % stride == 0) sample.push_back(v);
      }
    }
    const size_t rank = static_cast<size_t>(0.99 * static_cast<double>(sample.size() - 1));
    std::nth_element(sample.begin(), sample.begin() + static_cast<long>(rank), sample.end());
    out.value_max = sample[rank];
    if (!(out.value_max > out.value_min)) out.value_max = data_max;
  } else {
    out.value_max = data_max;
  }
  if (!(out.value_max > out.value_min)) out.value_max = out.value_min + 1.0;

  // Pass 2: the palette index of every known cell (0 = transparent elsewhere), +y up, each cell
  // repeated scale x scale times.
  const int scale = options.scale;
  const int width_px = out.width_cells * scale, height_px = out.height_cells * scale;
  std::vector<uint8_t> indices(size_t(width_px) * size_t(height_px), 0);
  const double to_level = 254.0 / (out.value_max - out.value_min);
  for (const auto& [t, tile] : layer.tiles()) {
    for (int r = 0; r < geometry::kTileCells; ++r) {
      const int32_t j = t.tj * geometry::kTileCells + r;
      if (j < lo.j || j > hi.j) continue;
      const size_t top_row = size_t(int64_t{hi.j} - j) * size_t(scale);
      uint8_t* row = indices.data() + top_row * size_t(width_px);
      const double* values = tile.data() + r * geometry::kTileCells;
      for (int c = 0; c < geometry::kTileCells; ++c) {
        const double v = values[c];
        if (std::isnan(v)) continue;
        const double level = std::clamp((v - out.value_min) * to_level, 0.0, 254.0);
        const auto index = static_cast<uint8_t>(1 + static_cast<int>(level + 0.5));
        const size_t col = size_t(int64_t{t.ti} * geometry::kTileCells + c - lo.i) * size_t(scale);
        std::fill(row + col, row + col + scale, index);
      }
    }
  }
  if (scale > 1) {  // copy each cell row down to the scale - 1 pixel rows below it
    for (int cell_row = 0; cell_row < out.height_cells; ++cell_row) {
      const uint8_t* first = indices.data() + size_t(cell_row) * scale * size_t(width_px);
      for (int k = 1; k < scale; ++k) {
        std::copy(first, first + width_px,
                  indices.data() + (size_t(cell_row) * scale + k) * size_t(width_px));
      }
    }
  }
  out.png = EncodePalettePng(width_px, height_px, indices, ViridisPalette());
  return out;
}

}  // namespace cleanmap::api

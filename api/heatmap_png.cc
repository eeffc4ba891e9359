#include "api/heatmap_png.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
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

// ColorBrewer YlOrBr, 5 classes (colorbrewer2.org), interpolated linearly between them.
constexpr std::array<std::array<uint8_t, 3>, 5> kYlOrBr = {
    {{255, 255, 212}, {254, 217, 142}, {254, 153, 41}, {217, 95, 14}, {153, 52, 4}}};

// The colour of level k in 0..254 (low to high).
std::array<uint8_t, 3> ColourAt(Colormap colormap, int k) {
  if (colormap == Colormap::kYlOrBr) {
    const double x = k / 254.0 * (kYlOrBr.size() - 1);
    const size_t a = std::min(kYlOrBr.size() - 2, static_cast<size_t>(x));
    const double f = x - static_cast<double>(a);
    std::array<uint8_t, 3> rgb;
    for (size_t c = 0; c < 3; ++c) {
      rgb[c] = static_cast<uint8_t>(std::lround((1 - f) * kYlOrBr[a][c] + f * kYlOrBr[a + 1][c]));
    }
    return rgb;
  }
  cv::Mat level(1, 1, CV_8UC1, cv::Scalar(std::round(k * 255.0 / 254.0)));
  cv::Mat bgr;
  cv::applyColorMap(level, bgr, cv::COLORMAP_VIRIDIS);
  const cv::Vec3b v = bgr.at<cv::Vec3b>(0, 0);
  return {v[2], v[1], v[0]};
}

// Palette index 0 is transparent (unknown cells); 1..255 are the map's 255 levels. Built once.
const std::vector<PaletteEntry>& PaletteOf(Colormap colormap) {
  static const auto build = [](Colormap m) {
    std::vector<PaletteEntry> p(256);
    p[0] = {0, 0, 0, 0};
    for (int k = 0; k < 255; ++k) {
      const auto rgb = ColourAt(m, k);
      p[static_cast<size_t>(k) + 1] = {rgb[0], rgb[1], rgb[2], 255};
    }
    return p;
  };
  static const std::vector<PaletteEntry> viridis = build(Colormap::kViridis);
  static const std::vector<PaletteEntry> ylorbr = build(Colormap::kYlOrBr);
  return colormap == Colormap::kYlOrBr ? ylorbr : viridis;
}

constexpr size_t kPercentileSample = 1 << 14;

}  // namespace

std::optional<Colormap> ParseColormap(const std::string& name) {
  if (name == "viridis") return Colormap::kViridis;
  if (name == "ylorbr") return Colormap::kYlOrBr;
  return std::nullopt;
}

const char* ToString(Colormap colormap) {
  return colormap == Colormap::kYlOrBr ? "ylorbr" : "viridis";
}

std::vector<std::string> ColormapStops(Colormap colormap, int count) {
  std::vector<std::string> stops;
  const std::vector<PaletteEntry>& palette = PaletteOf(colormap);
  for (int n = 0; n < count; ++n) {
    const int k = count > 1 ? static_cast<int>(std::lround(n * 254.0 / (count - 1))) : 0;
    const PaletteEntry& e = palette[static_cast<size_t>(k) + 1];
    char hex[8];
    std::snprintf(hex, sizeof hex, "#%02x%02x%02x", e.r, e.g, e.b);
    stops.emplace_back(hex);
  }
  return stops;
}

namespace {

// The extent, value range and count of a layer's known cells (an empty layer: one cell, 0..1).
struct LayerExtent {
  CellIndex lo{std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::max()};
  CellIndex hi{std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::min()};
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  int known = 0;
};

LayerExtent ExtentOf(const maps::TiledLayer& layer) {
  LayerExtent e;
  for (const auto& [t, tile] : layer.tiles()) {
    for (int k = 0; k < kCellsPerTile; ++k) {
      const double v = tile[k];
      if (std::isnan(v)) continue;
      const CellIndex c = GridGeometry::CellAt(t, k);
      e.lo = {std::min(e.lo.i, c.i), std::min(e.lo.j, c.j)};
      e.hi = {std::max(e.hi.i, c.i), std::max(e.hi.j, c.j)};
      e.min = std::min(e.min, v);
      e.max = std::max(e.max, v);
      ++e.known;
    }
  }
  if (e.known == 0) {
    e.lo = e.hi = {0, 0};
    e.min = 0.0;
    e.max = 1.0;
  }
  return e;
}

// The 99th percentile, from an evenly strided sample of at most 16k known values: exact for
// small layers, and within a hair of exact for large ones at a fraction of the cost.
double Percentile99(const maps::TiledLayer& layer, int known_cells) {
  const size_t stride = std::max<size_t>(1, static_cast<size_t>(known_cells) / kPercentileSample);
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
  return sample[rank];
}

// The palette index of every known cell (0 = transparent elsewhere), +y up, each cell repeated
// scale x scale times.
std::vector<uint8_t> PaletteIndices(const maps::TiledLayer& layer, const Heatmap& out,
                                    const LayerExtent& extent, int scale) {
  const int width_px = out.width_cells * scale, height_px = out.height_cells * scale;
  std::vector<uint8_t> indices(size_t(width_px) * size_t(height_px), 0);
  const double to_level = 254.0 / (out.value_max - out.value_min);
  for (const auto& [t, tile] : layer.tiles()) {
    for (int r = 0; r < geometry::kTileCells; ++r) {
      const int32_t j = t.tj * geometry::kTileCells + r;
      if (j < extent.lo.j || j > extent.hi.j) continue;
      const size_t top_row = size_t(int64_t{extent.hi.j} - j) * size_t(scale);
      uint8_t* row = indices.data() + top_row * size_t(width_px);
      const double* values = tile.data() + r * geometry::kTileCells;
      for (int c = 0; c < geometry::kTileCells; ++c) {
        const double v = values[c];
        if (std::isnan(v)) continue;
        const double level = std::clamp((v - out.value_min) * to_level, 0.0, 254.0);
        const auto index = static_cast<uint8_t>(1 + static_cast<int>(level + 0.5));
        const size_t col =
            size_t(int64_t{t.ti} * geometry::kTileCells + c - extent.lo.i) * size_t(scale);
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
  return indices;
}

}  // namespace

namespace {

// DefaultValueRange from an extent already measured (a render measures it for the image size).
ValueRange RangeOf(const maps::TiledLayer& layer, const LayerExtent& extent) {
  ValueRange range{std::min(0.0, extent.min), extent.max};
  if (extent.known > 0) {
    range.max = Percentile99(layer, extent.known);
    if (!(range.max > range.min)) range.max = extent.max;
  }
  if (!(range.max > range.min)) range.max = range.min + 1.0;
  return range;
}

}  // namespace

ValueRange DefaultValueRange(const maps::TiledLayer& layer) {
  return RangeOf(layer, ExtentOf(layer));
}

Heatmap RenderHeatmap(const maps::TiledLayer& layer, const GridGeometry& /*geometry*/,
                      const HeatmapOptions& options) {
  if (options.scale < 1 || options.scale > 32) {
    throw InvalidInput("scale must be between 1 and 32 pixels per cell");
  }
  const LayerExtent extent = ExtentOf(layer);
  Heatmap out;
  out.known_cells = extent.known;
  out.min_cell = extent.lo;
  // In 64 bits before narrowing: a layer may span (nearly) the whole int32 cell range.
  const int64_t width = int64_t{extent.hi.i} - extent.lo.i + 1,
                height = int64_t{extent.hi.j} - extent.lo.j + 1;
  const int64_t side_limit = options.max_pixels / options.scale;
  if (width > side_limit || height > side_limit ||
      width * height * options.scale * options.scale > options.max_pixels) {
    throw InvalidInput("heatmap would be " + std::to_string(width) + "x" + std::to_string(height) +
                       " cells at scale " + std::to_string(options.scale) + ", over the " +
                       std::to_string(options.max_pixels) + "-pixel limit");
  }
  out.width_cells = static_cast<int>(width);
  out.height_cells = static_cast<int>(height);
  const ValueRange range = options.value_min && options.value_max
                               ? ValueRange{*options.value_min, *options.value_max}
                               : RangeOf(layer, extent);
  out.value_min = options.value_min.value_or(range.min);
  out.value_max = options.value_max.value_or(range.max);
  if (!(out.value_max > out.value_min)) out.value_max = out.value_min + 1.0;
  const std::vector<uint8_t> indices = PaletteIndices(layer, out, extent, options.scale);
  out.png = EncodePalettePng(out.width_cells * options.scale, out.height_cells * options.scale,
                             indices, PaletteOf(options.colormap));
  return out;
}

}  // namespace cleanmap::api

#include "api/heatmap_png.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mapstore/errors.h"

namespace cleanmap::api {

using mapstore::CellIndex;
using mapstore::GridGeometry;
using mapstore::kCellsPerTile;

Heatmap RenderHeatmap(const mapstore::TiledLayer& layer, const GridGeometry& /*geometry*/,
                      const HeatmapOptions& options) {
  if (options.scale < 1 || options.scale > 32) {
    throw InvalidInput("scale must be between 1 and 32 pixels per cell");
  }
  // Extent and range of the known cells.
  CellIndex lo{std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::max()};
  CellIndex hi{std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::min()};
  double data_min = std::numeric_limits<double>::infinity(), data_max = -data_min;
  Heatmap out;
  std::vector<double> known;
  for (const auto& [t, tile] : layer.tiles()) {
    for (int k = 0; k < kCellsPerTile; ++k) {
      const double v = tile[k];
      if (std::isnan(v)) continue;
      known.push_back(v);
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
  out.width_cells = static_cast<int>(int64_t{hi.i} - lo.i + 1);
  out.height_cells = static_cast<int>(int64_t{hi.j} - lo.j + 1);
  const int64_t pixels =
      int64_t{out.width_cells} * out.height_cells * options.scale * options.scale;
  if (pixels > options.max_pixels) {
    throw InvalidInput("heatmap would be " + std::to_string(out.width_cells) + "x" +
                       std::to_string(out.height_cells) + " cells at scale " +
                       std::to_string(options.scale) + ", over the " +
                       std::to_string(options.max_pixels) + "-pixel limit");
  }
  out.value_min = options.value_min.value_or(std::min(0.0, data_min));
  if (options.value_max) {
    out.value_max = *options.value_max;
  } else if (!known.empty()) {
    const size_t rank = static_cast<size_t>(0.99 * static_cast<double>(known.size() - 1));
    std::nth_element(known.begin(), known.begin() + static_cast<long>(rank), known.end());
    out.value_max = known[rank];
    if (!(out.value_max > out.value_min)) out.value_max = data_max;
  } else {
    out.value_max = data_max;
  }
  if (!(out.value_max > out.value_min)) out.value_max = out.value_min + 1.0;

  // Grey levels 0..255 for known cells; alpha 0 for unknown ones.
  cv::Mat grey(out.height_cells, out.width_cells, CV_8UC1, cv::Scalar(0));
  cv::Mat alpha(out.height_cells, out.width_cells, CV_8UC1, cv::Scalar(0));
  const double span = out.value_max - out.value_min;
  for (const auto& [t, tile] : layer.tiles()) {
    for (int k = 0; k < kCellsPerTile; ++k) {
      const double v = tile[k];
      if (std::isnan(v)) continue;
      const CellIndex c = GridGeometry::CellAt(t, k);
      const int col = c.i - lo.i;
      const int row = hi.j - c.j;  // +y up
      const double f = std::clamp((v - out.value_min) / span, 0.0, 1.0);
      grey.at<uint8_t>(row, col) = static_cast<uint8_t>(std::lround(f * 255.0));
      alpha.at<uint8_t>(row, col) = 255;
    }
  }
  cv::Mat bgr;
  cv::applyColorMap(grey, bgr, cv::COLORMAP_VIRIDIS);
  std::vector<cv::Mat> channels;
  cv::split(bgr, channels);
  channels.push_back(alpha);
  cv::Mat bgra;
  cv::merge(channels, bgra);
  if (options.scale > 1) {
    cv::resize(bgra, bgra, cv::Size(), options.scale, options.scale, cv::INTER_NEAREST);
  }
  std::vector<uint8_t> png;
  cv::imencode(".png", bgra, png, {cv::IMWRITE_PNG_COMPRESSION, 3});
  out.png.assign(png.begin(), png.end());
  return out;
}

}  // namespace cleanmap::api

// Renders a layer as a PNG heatmap: one pixel per cell (or scale x scale), viridis colours,
// unknown (NaN) cells fully transparent, +y up (image row 0 is the northernmost cell row).
#pragma once

#include <optional>
#include <string>

#include "geometry/grid_geometry.h"
#include "maps/tiled_layer.h"

namespace cleanmap::api {

struct HeatmapOptions {
  int scale = 1;  // pixels per cell side, 1..32
  // Colour-scale ends. Defaults: min(0, data min) and the 99th percentile of the known values, so
  // that a few extreme cells (a person standing still for the whole slot) do not wash out the
  // paths everybody walks; values beyond the ends are drawn at the end colours.
  std::optional<double> value_min;
  std::optional<double> value_max;
  int max_pixels = 4096 * 4096;  // refuse larger images (InvalidInput)
};

struct Heatmap {
  std::string png;
  geometry::CellIndex min_cell;  // cell at the image's bottom-left
  int width_cells = 0;
  int height_cells = 0;
  double value_min = 0.0;  // value drawn as the darkest viridis colour
  double value_max = 1.0;  // value drawn as the brightest
  int known_cells = 0;
};

Heatmap RenderHeatmap(const maps::TiledLayer& layer, const geometry::GridGeometry& geometry,
                      const HeatmapOptions& options = {});

}  // namespace cleanmap::api

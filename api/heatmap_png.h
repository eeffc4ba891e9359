// Renders a layer as a PNG heatmap: one pixel per cell (or scale x scale), a sequential colour
// map (viridis for people, yellow-orange-brown for dirt, so both overlays read apart), unknown
// (NaN) cells fully transparent, +y up (image row 0 is the northernmost cell row).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "geometry/grid_geometry.h"
#include "maps/tiled_layer.h"

namespace cleanmap::api {

// viridis: OpenCV's; ylorbr: ColorBrewer's YlOrBr (light yellow to dark brown), for dirt.
enum class Colormap { kViridis, kYlOrBr };
std::optional<Colormap> ParseColormap(const std::string& name);
const char* ToString(Colormap colormap);
// `count` colours evenly along the map, low to high, as "#rrggbb" (a legend's gradient stops).
std::vector<std::string> ColormapStops(Colormap colormap, int count);

struct ValueRange {
  double min = 0.0;
  double max = 1.0;
};
// The colour-scale ends a layer gets by default: min(0, data min) and the 99th percentile of the
// known values, so that a few extreme cells (a person standing still for the whole slot) do not
// wash out the paths everybody walks. An empty layer: 0..1.
ValueRange DefaultValueRange(const maps::TiledLayer& layer);

struct HeatmapOptions {
  int scale = 1;  // pixels per cell side, 1..32
  Colormap colormap = Colormap::kViridis;
  // Colour-scale ends (default: DefaultValueRange); values beyond them get the end colours.
  std::optional<double> value_min;
  std::optional<double> value_max;
  int max_pixels = 4096 * 4096;  // refuse larger images (InvalidInput)
};

struct Heatmap {
  std::string png;
  geometry::CellIndex min_cell;  // cell at the image's bottom-left
  int width_cells = 0;
  int height_cells = 0;
  double value_min = 0.0;  // value drawn as the colour map's first colour
  double value_max = 1.0;  // value drawn as its last
  int known_cells = 0;
};

Heatmap RenderHeatmap(const maps::TiledLayer& layer, const geometry::GridGeometry& geometry,
                      const HeatmapOptions& options = {});

}  // namespace cleanmap::api

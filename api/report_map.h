// The mission report's maps as inline SVG in map metres: raster layers (PNGs placed by the area
// they cover), zone outlines with their names, numbered markers (the dirt spots) set beside
// their spot so that they cover neither it nor each other, axes with ticks in metres (map frame:
// x right, y up) and a scale bar. One SVG scales as a whole on screen and on paper, so a number
// stays on its spot and the ticks on their metres.
#pragma once

#include <string>
#include <vector>

#include "geometry/pose.h"

namespace cleanmap::api {

struct MapBounds {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // metres, map frame
  bool empty() const { return !(x1 > x0 && y1 > y0); }
  // The smallest bounds holding both (an empty one adds nothing).
  void Include(const MapBounds& other);
};

struct MapRaster {
  std::string png;   // row 0 is the top (largest y), as heatmap_png.h draws
  MapBounds bounds;  // what the whole image covers
};

struct MapOutline {
  std::string label;
  std::vector<geometry::Position> polygon;  // implicitly closed
};

struct MapMarker {
  int number = 0;
  geometry::Position at;
};

struct MapFigure {
  std::string label;               // what the figure shows, for screen readers
  MapBounds bounds;                // the plotted area; rasters and outlines beyond it are cut off
  std::vector<MapRaster> rasters;  // the first at the bottom
  std::vector<MapOutline> outlines;
  std::vector<MapMarker> markers;
};

struct MapFigureLayout {
  // The largest the figure may be, in CSS pixels: 680 fits the text width of an A4 page with
  // 14 mm margins (and of a Letter page), so the printed map is as large as the screen's.
  double max_width_px = 680;
  double max_height_px = 560;
  double marker_radius_px = 8;
  double dot_radius_px = 3;  // the dot on the spot itself
};

// The smallest 1, 2 or 5 x 10^k (metres) that divides `span` into at most max_intervals.
double NiceStep(double span, int max_intervals);

// Where a marker's label goes, in the figure's pixels (the label's centre): beside the spot
// (px, py), at the first of the positions tried (round the spot, moving outwards) that keeps
// clear of the labels `placed` so far and of every spot's dot in `dots` (so that no label hides
// another spot), inside the plot [left, right] x [top, bottom].
struct LabelPlacement {
  double x = 0, y = 0;
};
LabelPlacement PlaceLabel(double px, double py, const std::vector<LabelPlacement>& placed,
                          const std::vector<LabelPlacement>& dots, double radius, double left,
                          double top, double right, double bottom);

// The figure as an `<svg>` element, `class="map"`, with one `<g class="spot" data-spot="N">` per
// marker; a figure with empty bounds gives "".
std::string MapFigureSvg(const MapFigure& figure, const MapFigureLayout& layout = {});

// Text for HTML and SVG: & < > " escaped.
std::string EscapeXml(const std::string& text);

}  // namespace cleanmap::api

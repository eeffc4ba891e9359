#include "api/report_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

namespace cleanmap::api {
namespace {

std::string Base64(const std::string& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t b0 = static_cast<unsigned char>(bytes[i]);
    const uint32_t b1 = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    const uint32_t b2 = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
    const uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

std::string Num(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The largest 1, 2 or 5 x 10^k not above v (v > 0): a scale bar's length.
double NiceBelow(double v) {
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * p <= v * (1 + 1e-9)) return m * p;
  }
  return p;
}

// Metres to the figure's pixels: the plot's top-left corner and pixels per metre.
struct Frame {
  MapBounds b;
  double left = 0, top = 0, k = 1;
  double width() const { return (b.x1 - b.x0) * k; }
  double height() const { return (b.y1 - b.y0) * k; }
  double X(double x) const { return left + (x - b.x0) * k; }
  double Y(double y) const { return top + (b.y1 - y) * k; }
};

// Figure margins, pixels: tick labels and the y title on the left, tick labels, the x title and
// the scale bar below.
constexpr double kLeft = 54, kRight = 14, kTop = 10, kBottom = 48;

// The rasters and zone outlines in a nested SVG whose viewBox is in metres (y negated, as SVG's
// y runs down): it places each image by the area it covers and cuts off what lies outside.
void WriteLayers(const MapFigure& f, const Frame& frame, std::ostringstream& s) {
  const MapBounds& b = f.bounds;
  s << "<svg x=\"" << Num(frame.left, 2) << "\" y=\"" << Num(frame.top, 2) << "\" width=\""
    << Num(frame.width(), 2) << "\" height=\"" << Num(frame.height(), 2) << "\" viewBox=\""
    << Num(b.x0, 3) << " " << Num(-b.y1, 3) << " " << Num(b.x1 - b.x0, 3) << " "
    << Num(b.y1 - b.y0, 3) << "\" preserveAspectRatio=\"none\">";
  for (const MapRaster& r : f.rasters) {
    if (r.png.empty() || r.bounds.empty()) continue;
    s << "<image x=\"" << Num(r.bounds.x0, 3) << "\" y=\"" << Num(-r.bounds.y1, 3) << "\" width=\""
      << Num(r.bounds.x1 - r.bounds.x0, 3) << "\" height=\"" << Num(r.bounds.y1 - r.bounds.y0, 3)
      << "\" preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" "
         "href=\"data:image/png;base64,"
      << Base64(r.png) << "\"/>";
  }
  for (const MapOutline& o : f.outlines) {
    s << "<polygon class=\"zone\" vector-effect=\"non-scaling-stroke\" points=\"";
    for (const auto& p : o.polygon) s << Num(p.x, 3) << "," << Num(-p.y, 3) << " ";
    s << "\"/>";
  }
  s << "</svg>";
  for (const MapOutline& o : f.outlines) {  // names in pixels, at each zone's top-left corner
    if (o.polygon.empty()) continue;
    double x = o.polygon[0].x, y = o.polygon[0].y;
    for (const auto& p : o.polygon) x = std::min(x, p.x), y = std::max(y, p.y);
    s << "<text class=\"zone-name\" x=\""
      << Num(std::clamp(frame.X(x), frame.left, frame.left + frame.width()) + 4, 1) << "\" y=\""
      << Num(std::clamp(frame.Y(y), frame.top, frame.top + frame.height()) + 13, 1) << "\">"
      << EscapeXml(o.label) << "</text>";
  }
}

void WriteMarkers(const MapFigure& f, const Frame& frame, const MapFigureLayout& layout,
                  std::ostringstream& s) {
  std::vector<LabelPlacement> placed, dots;
  for (const MapMarker& m : f.markers) dots.push_back({frame.X(m.at.x), frame.Y(m.at.y)});
  const double r = layout.marker_radius_px;
  for (const MapMarker& m : f.markers) {
    const double px = frame.X(m.at.x), py = frame.Y(m.at.y);
    const LabelPlacement at = PlaceLabel(px, py, placed, dots, r, frame.left, frame.top,
                                         frame.left + frame.width(), frame.top + frame.height());
    placed.push_back(at);
    s << "<g class=\"spot\" data-spot=\"" << m.number << "\"><line x1=\"" << Num(px, 1)
      << "\" y1=\"" << Num(py, 1) << "\" x2=\"" << Num(at.x, 1) << "\" y2=\"" << Num(at.y, 1)
      << "\"/><circle class=\"at\" cx=\"" << Num(px, 1) << "\" cy=\"" << Num(py, 1) << "\" r=\""
      << Num(layout.dot_radius_px, 1) << "\"/><circle cx=\"" << Num(at.x, 1) << "\" cy=\""
      << Num(at.y, 1) << "\" r=\"" << Num(r, 1) << "\"/><text x=\"" << Num(at.x, 1) << "\" y=\""
      << Num(at.y, 1) << "\" dy=\".35em\">" << m.number << "</text></g>";
  }
}

// Ticks every NiceStep metres on both axes (about one per 70 px across, 40 px up), the axes'
// titles, and a scale bar a quarter of the width at most.
void WriteAxes(const Frame& frame, std::ostringstream& s) {
  const MapBounds& b = frame.b;
  const double bottom = frame.top + frame.height();
  s << "<rect class=\"frame\" x=\"" << Num(frame.left, 2) << "\" y=\"" << Num(frame.top, 2)
    << "\" width=\"" << Num(frame.width(), 2) << "\" height=\"" << Num(frame.height(), 2)
    << "\"/><g class=\"axes\">";
  auto ticks = [&](double lo, double hi, double pixels, double spacing, auto&& write) {
    const double step = NiceStep(hi - lo, std::max(1, static_cast<int>(pixels / spacing)));
    const int digits = step >= 1 ? 0 : step >= 0.1 ? 1 : 2;
    for (double n = std::ceil(lo / step - 1e-9); n * step <= hi + 1e-9 * step; ++n) {
      write(n * step, Num(n == 0 ? 0.0 : n * step, digits));
    }
  };
  ticks(b.x0, b.x1, frame.width(), 70, [&](double x, const std::string& label) {
    const double px = frame.X(x);
    s << "<line x1=\"" << Num(px, 1) << "\" y1=\"" << Num(bottom, 1) << "\" x2=\"" << Num(px, 1)
      << "\" y2=\"" << Num(bottom + 4, 1) << "\"/><text class=\"tick-x\" x=\"" << Num(px, 1)
      << "\" y=\"" << Num(bottom + 15, 1) << "\">" << label << "</text>";
  });
  ticks(b.y0, b.y1, frame.height(), 40, [&](double y, const std::string& label) {
    const double py = frame.Y(y);
    s << "<line x1=\"" << Num(frame.left - 4, 1) << "\" y1=\"" << Num(py, 1) << "\" x2=\""
      << Num(frame.left, 1) << "\" y2=\"" << Num(py, 1) << "\"/><text class=\"tick-y\" x=\""
      << Num(frame.left - 6, 1) << "\" y=\"" << Num(py, 1) << "\" dy=\".35em\">" << label
      << "</text>";
  });
  const double centre_y = frame.top + frame.height() / 2;
  s << "<text class=\"title-x\" x=\"" << Num(frame.left + frame.width() / 2, 1) << "\" y=\""
    << Num(bottom + 36, 1) << "\">x (m)</text><text class=\"title-y\" x=\"12\" y=\""
    << Num(centre_y, 1) << "\" transform=\"rotate(-90 12 " << Num(centre_y, 1)
    << ")\">y (m)</text>";
  const double bar = NiceBelow((b.x1 - b.x0) / 4), bar_px = bar * frame.k;
  const double bar_y = bottom + 31;
  s << "<g class=\"scale-bar\" data-metres=\"" << Num(bar, bar >= 1 ? 0 : 2) << "\"><rect x=\""
    << Num(frame.left, 1) << "\" y=\"" << Num(bar_y, 1) << "\" width=\"" << Num(bar_px, 2)
    << "\" height=\"4\"/><text x=\"" << Num(frame.left + bar_px + 5, 1) << "\" y=\""
    << Num(bar_y + 2, 1) << "\" dy=\".35em\">" << Num(bar, bar >= 1 ? 0 : 2) << " m</text></g>";
  s << "</g>";
}

}  // namespace

void MapBounds::Include(const MapBounds& other) {
  if (other.empty()) return;
  if (empty()) {
    *this = other;
    return;
  }
  x0 = std::min(x0, other.x0), y0 = std::min(y0, other.y0);
  x1 = std::max(x1, other.x1), y1 = std::max(y1, other.y1);
}

double NiceStep(double span, int max_intervals) {
  if (!(span > 0) || max_intervals < 1) return 1.0;
  const double least = span / max_intervals;
  const double p = std::pow(10.0, std::floor(std::log10(least)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= least * (1 - 1e-9)) return m * p;
  }
  return 10 * p;
}

LabelPlacement PlaceLabel(double px, double py, const std::vector<LabelPlacement>& placed,
                          const std::vector<LabelPlacement>& dots, double radius, double left,
                          double top, double right, double bottom) {
  // Up-right first (as one writes a label beside a point), then the other diagonals, then the
  // sides; the nearest ring first, so a label stays as close to its spot as it can. Degrees from
  // +x, clockwise on the page (pixel y runs down): -45 is up and to the right.
  static constexpr std::array<double, 8> kDirections = {-45, -135, 45, 135, -90, 90, 0, 180};
  const double clear = 2 * radius + 1, clear_of_dots = radius + 4;
  std::vector<LabelPlacement> tried;
  for (double ring : {1.9, 3.4, 4.9, 6.4}) {
    for (double degrees : kDirections) {
      const double a = degrees * M_PI / 180;
      const LabelPlacement at{px + std::cos(a) * ring * radius, py + std::sin(a) * ring * radius};
      tried.push_back(at);
      if (at.x - radius < left || at.x + radius > right || at.y - radius < top ||
          at.y + radius > bottom) {
        continue;
      }
      auto near = [&at](double distance) {
        return [&at, distance](const LabelPlacement& p) {
          return std::hypot(p.x - at.x, p.y - at.y) < distance;
        };
      };
      if (std::none_of(placed.begin(), placed.end(), near(clear)) &&
          std::none_of(dots.begin(), dots.end(), near(clear_of_dots))) {
        return at;
      }
    }
  }
  // Crowded everywhere: beside the spot, inside the plot, overlapping as it must.
  return {std::clamp(tried[0].x, left + radius, std::max(left + radius, right - radius)),
          std::clamp(tried[0].y, top + radius, std::max(top + radius, bottom - radius))};
}

std::string MapFigureSvg(const MapFigure& figure, const MapFigureLayout& layout) {
  if (figure.bounds.empty()) return "";
  Frame frame;
  frame.b = figure.bounds;
  frame.left = kLeft;
  frame.top = kTop;
  const double span_x = frame.b.x1 - frame.b.x0, span_y = frame.b.y1 - frame.b.y0;
  frame.k = std::min((layout.max_width_px - kLeft - kRight) / span_x,
                     (layout.max_height_px - kTop - kBottom) / span_y);
  const double width = kLeft + frame.width() + kRight, height = kTop + frame.height() + kBottom;
  std::ostringstream s;
  s << "<svg class=\"map\" xmlns=\"http://www.w3.org/2000/svg\" role=\"img\" aria-label=\""
    << EscapeXml(figure.label) << "\" viewBox=\"0 0 " << Num(width, 1) << " " << Num(height, 1)
    << "\" width=\"" << Num(width, 1) << "\" height=\"" << Num(height, 1) << "\">";
  WriteLayers(figure, frame, s);
  WriteAxes(frame, s);
  WriteMarkers(figure, frame, layout, s);
  s << "</svg>";
  return s.str();
}

std::string EscapeXml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace cleanmap::api

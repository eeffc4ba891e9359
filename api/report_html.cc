#include "api/report_html.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "api/heatmap_png.h"
#include "common/time_format.h"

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

std::string Escape(const std::string& text) {
  std::string out;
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

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string Image(const std::string& png, const std::string& alt) {
  if (png.empty()) return "<p class=\"none\">" + Escape(alt) + ": nothing to show</p>";
  return "<img alt=\"" + Escape(alt) + "\" src=\"data:image/png;base64," + Base64(png) + "\">";
}

}  // namespace

namespace {

// Coverage map: walls and shelves 0.5, swept floor 0, dirt spots 1 (viridis: teal, purple,
// yellow), the rest transparent.
maps::TiledLayer CoverageMap(mapstore::MapStore& store, const planning::MissionReport& r) {
  const auto& m = r.summary.mission;
  maps::TiledLayer map(std::numeric_limits<double>::quiet_NaN());
  if (const auto walls = store.GetStaticMap(m.site_id)) {
    for (int32_t j = walls->j0; j < walls->j0 + walls->height; ++j) {
      for (int32_t i = walls->i0; i < walls->i0 + walls->width; ++i) {
        if (walls->At(i, j) > 0) map.At({i, j}) = 0.5;
      }
    }
  }
  for (const auto& [t, tile] : r.coverage.tiles()) {
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      if (!std::isnan(tile[static_cast<size_t>(k)])) {
        map.At({t.ti * geometry::kTileCells + k % geometry::kTileCells,
                t.tj * geometry::kTileCells + k / geometry::kTileCells}) = 0.0;
      }
    }
  }
  const auto dirt = store.ReadMissionLayer(m.id, maps::StoredLayer::kDirtState);
  for (const auto& [t, tile] : dirt.tiles()) {
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      if (tile[static_cast<size_t>(k)] == 1.0) {
        map.At({t.ti * geometry::kTileCells + k % geometry::kTileCells,
                t.tj * geometry::kTileCells + k / geometry::kTileCells}) = 1.0;
      }
    }
  }
  return map;
}

std::string RenderOrEmpty(const maps::TiledLayer& layer, const geometry::GridGeometry& geometry,
                          std::optional<double> value_max) {
  if (layer.tiles().empty()) return "";
  HeatmapOptions options;
  options.scale = 3;
  options.max_pixels = 2048 * 2048;
  if (value_max) {
    options.value_min = 0.0;
    options.value_max = value_max;
  }
  return RenderHeatmap(layer, geometry, options).png;
}

// The coverage map with each listed dirt spot's number over it (positioned in percent of the
// image, so it stays on its spot however the page scales the map).
std::string CoverageWithSpots(const maps::TiledLayer& map, const geometry::GridGeometry& geometry,
                              const planning::MissionReport& r) {
  if (map.tiles().empty()) return Image("", "coverage map");
  HeatmapOptions options;
  options.scale = 3;
  options.max_pixels = 2048 * 2048;
  options.value_min = 0.0;
  options.value_max = 1.0;
  const Heatmap heatmap = RenderHeatmap(map, geometry, options);
  std::ostringstream h;
  h << "<div class=\"map\">" << Image(heatmap.png, "coverage map");
  for (const auto& s : r.dirt_spots) {
    const geometry::CellIndex c = geometry.CellOf({s.x, s.y});
    const double left = 100.0 * (c.i - heatmap.min_cell.i + 0.5) / heatmap.width_cells;
    const double top =
        100.0 * (heatmap.min_cell.j + heatmap.height_cells - 1 - c.j + 0.5) / heatmap.height_cells;
    h << "<span class=\"spot\" style=\"left:" << Fixed(left, 2) << "%;top:" << Fixed(top, 2)
      << "%\">" << s.number << "</span>";
  }
  h << "</div>";
  return h.str();
}

// The zones, dirt spots and floor objects of the mission, as tables.
void WriteTables(const planning::MissionReport& r, std::ostringstream& h) {
  h << "<h2>Zones</h2><table><tr><th>zone</th><th>area m&sup2;</th><th>swept m&sup2;</th>"
    << "<th>missed m&sup2;</th></tr>";
  for (const auto& z : r.zones) {
    h << "<tr><td>" << Escape(z.zone) << "</td><td>" << Fixed(z.area_m2, 1) << "</td><td>"
      << Fixed(z.covered_m2, 1) << "</td><td>" << Fixed(z.missed_m2, 1) << "</td></tr>";
  }
  h << "</table>\n<h2>Dirt spots</h2><p>" << r.dirt_spots_total << " spots, "
    << Fixed(r.dirt_area_m2, 2) << " m&sup2; in all, largest first; the numbers are on the map."
    << "</p><table><tr><th>#</th><th>x m</th><th>y m</th><th>area m&sup2;</th></tr>";
  for (const auto& s : r.dirt_spots) {
    h << "<tr><td>" << s.number << "</td><td>" << Fixed(s.x, 2) << "</td><td>" << Fixed(s.y, 2)
      << "</td><td>" << Fixed(s.area_m2, 2) << "</td></tr>";
  }
  if (r.dirt_spots_total > static_cast<int>(r.dirt_spots.size())) {
    h << "<tr><td colspan=\"4\">and " << r.dirt_spots_total - static_cast<int>(r.dirt_spots.size())
      << " smaller spots</td></tr>";
  }
  h << "</table>\n<h2>Floor objects met</h2><table><tr><th>x m</th><th>y m</th>"
    << "<th>footprint m</th><th>height m</th><th>sightings</th></tr>";
  for (const auto& o : r.objects) {
    h << "<tr><td>" << Fixed(o.x, 2) << "</td><td>" << Fixed(o.y, 2) << "</td><td>"
      << Fixed(o.width, 2) << " x " << Fixed(o.length, 2) << "</td><td>" << Fixed(o.height, 2)
      << "</td><td>" << o.sightings << "</td></tr>";
  }
  h << "</table>\n";
}

}  // namespace

std::string MissionReportHtml(mapstore::MapStore& store, const planning::MissionReport& r) {
  const auto& m = r.summary.mission;
  const maps::Site site = store.GetSite(m.site_id);
  const geometry::GridGeometry geometry(site.cell_size);
  const std::string coverage = CoverageWithSpots(CoverageMap(store, r), geometry, r);
  const std::string people_png = RenderOrEmpty(
      store.ReadMissionLayer(m.id, maps::StoredLayer::kPersonSeconds), geometry, std::nullopt);

  std::ostringstream h;
  h << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
    << "<title>Mission " << Escape(m.id) << "</title><style>"
    << "body{font:15px/1.4 system-ui,sans-serif;margin:2em;color:#222}"
    << "table{border-collapse:collapse;margin:.5em 0 1.5em}td,th{border:1px solid #ccc;"
    << "padding:.2em .6em;text-align:left}img{max-width:100%;image-rendering:pixelated;"
    << "border:1px solid #ccc}.none{color:#777}h2{margin-top:1.5em}"
    << ".map{position:relative;display:inline-block}.map img{display:block}"
    << ".spot{position:absolute;transform:translate(-50%,-50%);font:bold 12px system-ui;"
    << "color:#000;background:#ffe14d;border:1px solid #000;border-radius:9px;padding:0 4px}"
    << "@media print{body{margin:0}h2{break-after:avoid}img{max-height:45vh}}"
    << "</style></head><body>\n";
  h << "<h1>Mission " << Escape(m.id) << "</h1>\n<table>"
    << "<tr><th>site</th><td>" << Escape(site.name) << "</td></tr>"
    << "<tr><th>robot</th><td>" << Escape(m.robot) << "</td></tr>"
    << "<tr><th>start</th><td>" << (m.start_t ? FormatRfc3339(*m.start_t) : "-")
    << "</td></tr><tr><th>end</th><td>" << (m.end_t ? FormatRfc3339(*m.end_t) : "-")
    << "</td></tr><tr><th>duration</th><td>" << Fixed(r.duration_s / 60, 1) << " min</td></tr>"
    << "<tr><th>path</th><td>" << Fixed(r.path_length_m, 1) << " m</td></tr>"
    << "<tr><th>area swept</th><td>" << Fixed(r.covered_m2, 1) << " m&sup2;</td></tr>"
    << "<tr><th>people met</th><td>" << r.people_met << " (closest "
    << Fixed(r.closest_approach_m, 2) << " m)</td></tr></table>\n";
  h << "<h2>Coverage and dirt</h2>" << coverage
    << "<p>Purple: floor the deck swept; yellow: dirt found (numbered spots as in the table); "
    << "teal: walls and shelves. North up, " << Fixed(site.cell_size, 2) << " m per cell.</p>\n";
  WriteTables(r, h);
  h << "<h2>People during the mission</h2>" << Image(people_png, "person-seconds")
    << "<p>Person-seconds per cell (viridis, brighter is more).</p>\n";
  h << "<h2>" << Escape(site.name) << ", last 30 days</h2><table>"
    << "<tr><th>missions</th><td>" << r.rolling.missions << "</td></tr>"
    << "<tr><th>area swept</th><td>" << Fixed(r.rolling.covered_m2, 0) << " m&sup2;</td></tr>"
    << "<tr><th>dirt spots found</th><td>" << r.rolling.dirt_spots << "</td></tr>"
    << "<tr><th>people met</th><td>" << r.rolling.people_met << "</td></tr></table>\n";
  h << "</body></html>\n";
  return h.str();
}

}  // namespace cleanmap::api

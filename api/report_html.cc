#include "api/report_html.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "api/heatmap_png.h"
#include "api/png_writer.h"
#include "api/report_map.h"
#include "api/site_locale.h"
#include "common/errors.h"
#include "maps/local_time.h"

namespace cleanmap::api {
namespace {

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// `45 s`, `20 min`, `1 h 05 min`.
std::string DurationText(double seconds) {
  if (!(seconds >= 0)) return "-";
  if (seconds < 59.5) return Fixed(seconds, 0) + " s";
  const long minutes = std::lround(seconds / 60);
  if (minutes < 60) return std::to_string(minutes) + " min";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld h %02ld min", minutes / 60, minutes % 60);
  return buf;
}

// A legend's number: whole from 10 up, two significant digits below (as the tablet's legends).
std::string LegendNumber(double v) {
  if (v == 0) return "0";
  if (std::abs(v) >= 10) return Fixed(v, 0);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", v);
  return buf;
}

// `1 spot`, `3 spots`.
std::string Count(int n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string Hex(const PaletteEntry& e) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", e.r, e.g, e.b);
  return buf;
}

// The coverage map's colours (its key says which is which): floor the static map knows in light
// grey so that floor left unswept shows, walls and shelves dark, swept floor blue, dirt orange.
constexpr PaletteEntry kClear{0, 0, 0, 0};
constexpr PaletteEntry kFloor{234, 234, 234, 255};
constexpr PaletteEntry kWall{74, 74, 74, 255};
constexpr PaletteEntry kSwept{142, 197, 234, 255};
constexpr PaletteEntry kDirt{217, 95, 14, 255};
// Walls over the people map: mid grey reads on viridis' dark purple and on the white page.
constexpr PaletteEntry kWallOverPeople{165, 165, 165, 255};
// No report image beyond this many pixels (a stray pose kilometres off would ask for more).
constexpr int64_t kMaxRasterPixels = 4096 * 4096;

// The site's static map at one pixel per cell, unknown cells clear.
MapRaster StaticMapRaster(const maps::StaticMap& map, PaletteEntry free, PaletteEntry occupied) {
  if (map.width <= 0 || map.height <= 0) return {};
  std::vector<uint8_t> indices(static_cast<size_t>(map.width) * static_cast<size_t>(map.height));
  for (int32_t row = 0; row < map.height; ++row) {
    const int32_t j = map.height - 1 - row;  // +y up: the top row is the last j
    for (int32_t i = 0; i < map.width; ++i) {
      const int8_t v = map.cells[static_cast<size_t>(j) * map.width + i];
      indices[static_cast<size_t>(row) * map.width + i] = v < 0 ? 0 : v == 0 ? 1 : 2;
    }
  }
  const double s = map.cell_size;
  return {EncodePalettePng(map.width, map.height, indices, {kClear, free, occupied}),
          {map.i0 * s, map.j0 * s, (map.i0 + map.width) * s, (map.j0 + map.height) * s}};
}

// A layer whose known cells hold palette indices, at one pixel per cell over their extent.
MapRaster CodesRaster(const maps::TiledLayer& codes, double cell_size,
                      const std::vector<PaletteEntry>& palette) {
  geometry::CellIndex lo{std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::max()};
  geometry::CellIndex hi{std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::min()};
  for (const auto& [t, tile] : codes.tiles()) {
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      if (std::isnan(tile[static_cast<size_t>(k)])) continue;
      const geometry::CellIndex c = geometry::GridGeometry::CellAt(t, k);
      lo = {std::min(lo.i, c.i), std::min(lo.j, c.j)};
      hi = {std::max(hi.i, c.i), std::max(hi.j, c.j)};
    }
  }
  const int64_t width = int64_t{hi.i} - lo.i + 1, height = int64_t{hi.j} - lo.j + 1;
  if (width <= 0 || height <= 0 || width * height > kMaxRasterPixels) return {};
  std::vector<uint8_t> indices(static_cast<size_t>(width * height), 0);
  for (const auto& [t, tile] : codes.tiles()) {
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      const double v = tile[static_cast<size_t>(k)];
      if (std::isnan(v)) continue;
      const geometry::CellIndex c = geometry::GridGeometry::CellAt(t, k);
      indices[static_cast<size_t>((hi.j - c.j) * width + (c.i - lo.i))] = static_cast<uint8_t>(v);
    }
  }
  return {EncodePalettePng(static_cast<int>(width), static_cast<int>(height), indices, palette),
          {lo.i * cell_size, lo.j * cell_size, (hi.i + 1) * cell_size, (hi.j + 1) * cell_size}};
}

// Swept cells (1) with the dirt found (2) over them.
MapRaster CoverageRaster(const planning::MissionReport& r, const maps::TiledLayer& dirt) {
  maps::TiledLayer codes(std::numeric_limits<double>::quiet_NaN());
  for (const auto& [t, tile] : r.coverage.tiles()) {
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      if (!std::isnan(tile[static_cast<size_t>(k)])) {
        codes.At(geometry::GridGeometry::CellAt(t, k)) = 1.0;
      }
    }
  }
  for (const auto& [t, tile] : dirt.tiles()) {
    for (int k = 0; k < geometry::kCellsPerTile; ++k) {
      if (tile[static_cast<size_t>(k)] == 1.0) codes.At(geometry::GridGeometry::CellAt(t, k)) = 2.0;
    }
  }
  return CodesRaster(codes, r.site.cell_size, {kClear, kSwept, kDirt});
}

std::string Swatch(const PaletteEntry& colour, const std::string& what) {
  return "<span><span class=\"swatch\" style=\"background:" + Hex(colour) + "\"></span>" + what +
         "</span>";
}

// The coverage map, its key, and how to read it.
std::string CoverageSection(const planning::MissionReport& r, const MapRaster& floor,
                            const MapRaster& coverage, const MapBounds& bounds) {
  MapFigure f;
  f.label = "Coverage map: floor swept, dirt found with the spots numbered, walls and zones";
  f.bounds = bounds;
  f.rasters = {floor, coverage};
  for (const auto& z : r.zones) f.outlines.push_back({z.zone, z.polygon});
  for (const auto& s : r.dirt_spots) f.markers.push_back({s.number, {s.x, s.y}});
  const std::string svg = MapFigureSvg(f);
  if (svg.empty()) {
    return "<p class=\"none\">none: the mission recorded no poses and the site has no static "
           "map</p>\n";
  }
  std::ostringstream h;
  h << "<figure id=\"coverage\">" << svg << "<figcaption><div class=\"key\">"
    << Swatch(kSwept, "swept by the deck") << Swatch(kDirt, "dirt found")
    << Swatch(kFloor, "floor not swept") << Swatch(kWall, "walls and shelves")
    << "<span><span class=\"swatch zone-swatch\"></span>zone</span>"
    << "<span><span class=\"spot-key\">1</span>dirt spot, as numbered in the table</span>"
    << "</div>Map frame in metres (x to the right, y up), " << Fixed(r.site.cell_size, 2)
    << " m cells.</figcaption></figure>\n";
  return h.str();
}

// The gradient of the colour map with its ends' values and the unit; `capped` when some cells
// are above the top value (drawn in the top colour).
std::string Legend(const Heatmap& heat, bool capped, const std::string& unit) {
  std::ostringstream h;
  h << "<div class=\"legend\" id=\"people-legend\"><span class=\"min\">"
    << LegendNumber(heat.value_min) << "</span><span class=\"bar\" style=\"background:"
    << "linear-gradient(90deg";
  for (const auto& stop : ColormapStops(Colormap::kViridis, 9)) h << "," << stop;
  h << ")\"></span><span class=\"max\">" << (capped ? "&ge; " : "") << LegendNumber(heat.value_max)
    << "</span><span class=\"unit\">" << unit << "</span></div>";
  return h.str();
}

// The mission's person-seconds as a heatmap; `none` says why there is none.
struct PeopleLayer {
  Heatmap heat;
  MapRaster raster;
  double most = 0;  // the busiest cell's value, above the scale's top when a few stand out
  std::string none;
};

PeopleLayer RenderPeople(mapstore::MapStore& store, const planning::MissionReport& r) {
  PeopleLayer people;
  const auto layer =
      store.ReadMissionLayer(r.summary.mission.id, maps::StoredLayer::kPersonSeconds);
  if (layer.tiles().empty()) {
    people.none = "none: the mission's people layer is empty";
    return people;
  }
  try {
    people.heat = RenderHeatmap(layer, geometry::GridGeometry(r.site.cell_size), {});
  } catch (const InvalidInput&) {
    people.none = "none drawn: the people layer is too large for one image";
    return people;
  }
  const double s = r.site.cell_size;
  const Heatmap& h = people.heat;
  people.raster = {h.png,
                   {h.min_cell.i * s, h.min_cell.j * s, (h.min_cell.i + h.width_cells) * s,
                    (h.min_cell.j + h.height_cells) * s}};
  people.most = -std::numeric_limits<double>::infinity();
  for (const auto& [t, tile] : layer.tiles()) {
    for (double v : tile) people.most = std::isnan(v) ? people.most : std::max(people.most, v);
  }
  return people;
}

// The person-seconds map with the walls over it, and its legend.
std::string PeopleSection(const planning::MissionReport& r, const PeopleLayer& people,
                          const MapRaster& walls, const MapBounds& bounds) {
  if (!people.none.empty()) return "<p class=\"none\">" + people.none + "</p>\n";
  MapFigure f{
      "People during the mission: person-seconds per cell", bounds, {people.raster, walls}, {}, {}};
  for (const auto& z : r.zones) f.outlines.push_back({z.zone, z.polygon});
  const std::string cell =
      Fixed(r.site.cell_size, 2) + " m &times; " + Fixed(r.site.cell_size, 2) + " m cell";
  const bool capped = people.most > people.heat.value_max;
  std::ostringstream h;
  h << "<figure id=\"people\">" << MapFigureSvg(f) << "<figcaption>"
    << Legend(people.heat, capped, "person-seconds per " + cell)
    << "How long people stood or walked on each cell while the robot could see it (brighter is "
       "longer; cells it never saw are white); walls and shelves in grey."
    << (capped ? " The busiest cells, above the top of the scale, had up to " +
                     LegendNumber(people.most) + " person-seconds."
               : std::string())
    << "</figcaption></figure>\n";
  return h.str();
}

// One style sheet for the report and the index: screen and paper (the page size is set apart,
// per site); colours print as they show.
constexpr char kStyle[] =
    "body{font:15px/1.45 system-ui,sans-serif;margin:2em auto;max-width:720px;padding:0 1em;"
    "color:#222;-webkit-print-color-adjust:exact;print-color-adjust:exact}"
    "h1{font-size:1.6em;margin:0 0 .2em}.sub{color:#555;margin:0 0 1em}"
    "h2{font-size:1.2em;margin:1.6em 0 .4em;border-bottom:1px solid #ddd;padding-bottom:.15em}"
    "table{border-collapse:collapse;margin:.4em 0 1em}td,th{border:1px solid #ccc;"
    "padding:.2em .6em;text-align:left}.n{text-align:right;font-variant-numeric:tabular-nums}"
    "table.summary th{background:#f4f4f4;font-weight:600}.none{color:#666;font-style:italic}"
    "figure{margin:.5em 0 1em}figcaption{font-size:.9em;color:#444}"
    "svg.map{display:block;max-width:100%;height:auto;font:11px system-ui,sans-serif}"
    ".frame{fill:none;stroke:#999}.axes line{stroke:#555}.axes text{fill:#333}"
    ".tick-x,.title-x,.title-y{text-anchor:middle}.tick-y{text-anchor:end}"
    ".scale-bar rect{fill:#222}"
    ".zone{fill:none;stroke:#1f4e9c;stroke-width:1.5;stroke-dasharray:6 3}"
    "#people .zone{stroke:#fff}"
    ".zone-name{fill:#1f4e9c;font-weight:600;paint-order:stroke;stroke:#fff;stroke-width:3px}"
    ".spot line{stroke:#111}.spot circle{fill:#fff;stroke:#111;stroke-width:1.2}"
    ".spot .at{fill:#d95f0e;stroke-width:1}.spot text{font:bold 10px "
    "system-ui,sans-serif;text-anchor:middle}"
    ".key{display:flex;flex-wrap:wrap;gap:.3em 1.2em;margin:.5em 0}"
    ".swatch{display:inline-block;width:.9em;height:.9em;vertical-align:-.1em;"
    "margin-right:.35em;border:1px solid #888}.zone-swatch{border:2px dashed #1f4e9c}"
    ".spot-key{display:inline-block;min-width:1.1em;margin-right:.35em;border:1px solid #111;"
    "border-radius:50%;text-align:center;font:bold 10px/1.3 system-ui,sans-serif}"
    ".legend{display:flex;flex-wrap:wrap;align-items:center;gap:.5em;margin:.5em 0}"
    ".legend .bar{display:inline-block;width:200px;height:.8em;border:1px solid #888}"
    "@media print{body{margin:0;max-width:none;padding:0;font-size:10.5pt}h2{break-after:avoid}"
    "figure,tr{break-inside:avoid}}";

std::string PageHead(const std::string& title, const maps::Site& site) {
  return std::string("<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">") +
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>" +
         EscapeXml(title) +
         "</title><style>@page{size:" + CssPageSize(PaperSizeFor(site.timezone)) + ";margin:14mm}" +
         kStyle + "</style></head><body>\n";
}

// A mission id as one path segment of a link: everything but unreserved characters escaped.
std::string UrlPathSegment(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      out += static_cast<char>(c);
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      out += buf;
    }
  }
  return out;
}

std::string LocalOr(const maps::Site& site, const std::optional<double>& t, const char* absent) {
  return t ? FormatLocalMinutes(site.timezone, *t) : absent;
}

// `Monday 2026-12-07`: people plan cleaning by the weekday.
std::string LocalDayText(const maps::Site& site, double t) {
  static const char* kDays[] = {"Monday", "Tuesday",  "Wednesday", "Thursday",
                                "Friday", "Saturday", "Sunday"};
  const std::string day = FormatLocalDay(site.timezone, t);
  const auto date = maps::ParseLocalDate(day);
  return date ? std::string(kDays[date->weekday]) + " " + day : day;
}

void WriteHeader(const planning::MissionReport& r, std::ostringstream& h) {
  const auto& m = r.summary.mission;
  const maps::Site& site = r.site;
  h << "<h1>" << EscapeXml(site.name) << ": cleaning report</h1>\n<p class=\"sub\">Mission "
    << EscapeXml(m.id) << " by robot " << EscapeXml(m.robot)
    << (m.start_t ? ", " + LocalDayText(site, *m.start_t) : std::string())
    << ". Times are local to the site (" << EscapeXml(site.timezone)
    << ") with their offset from UTC.</p>\n<table class=\"summary\">"
    << "<tr><th>start</th><td>" << LocalOr(site, m.start_t, "not recorded") << "</td></tr>"
    << "<tr><th>end</th><td>" << LocalOr(site, m.end_t, "not ended") << "</td></tr>"
    << "<tr><th>duration</th><td>" << (m.start_t && m.end_t ? DurationText(r.duration_s) : "-")
    << "</td></tr><tr><th>path driven</th><td>" << Fixed(r.path_length_m, 0) << " m</td></tr>"
    << "<tr><th>floor swept</th><td>" << Fixed(r.covered_m2, 1) << " m&sup2;</td></tr>"
    << "<tr><th>dirt found</th><td>"
    << (r.dirt_spots_total == 0
            ? std::string("none")
            : Count(r.dirt_spots_total, "spot") + ", " + Fixed(r.dirt_area_m2, 2) + " m&sup2;")
    << "</td></tr><tr><th>floor objects met</th><td>"
    << (r.objects.empty() ? std::string("none") : std::to_string(r.objects.size()))
    << "</td></tr><tr><th>people met</th><td>";
  if (r.people_met == 0) {
    h << "none within " << Fixed(r.met_range_m, 0) << " m";
  } else {
    h << r.people_met << " within " << Fixed(r.met_range_m, 0) << " m of the robot";
    if (std::isfinite(r.closest_approach_m)) {
      h << ", the closest " << Fixed(r.closest_approach_m, 1) << " m away";
    }
  }
  h << "</td></tr></table>\n";
}

void WriteZones(const planning::MissionReport& r, std::ostringstream& h) {
  h << "<h2>Zones</h2>";
  if (r.zones.empty()) {
    h << "<p class=\"none\">none: the site has no zones</p>\n";
    return;
  }
  h << "<table id=\"zones\"><tr><th>zone</th><th class=\"n\">area m&sup2;</th>"
    << "<th class=\"n\">swept m&sup2;</th><th class=\"n\">swept</th>"
    << "<th class=\"n\">missed m&sup2;</th></tr>";
  for (const auto& z : r.zones) {
    h << "<tr><td>" << EscapeXml(z.zone) << "</td><td class=\"n\">" << Fixed(z.area_m2, 1)
      << "</td><td class=\"n\">" << Fixed(z.covered_m2, 1) << "</td><td class=\"n\">"
      << (z.area_m2 > 0 ? Fixed(100 * z.covered_m2 / z.area_m2, 0) + " %" : "-")
      << "</td><td class=\"n\">" << Fixed(z.missed_m2, 1) << "</td></tr>";
  }
  h << "</table>\n";
}

void WriteDirtSpots(const planning::MissionReport& r, std::ostringstream& h) {
  h << "<h2>Dirt spots</h2>";
  if (r.dirt_spots_total == 0) {
    h << "<p class=\"none\">none found</p>\n";
    return;
  }
  const int listed = static_cast<int>(r.dirt_spots.size());
  h << "<p>" << Count(r.dirt_spots_total, "spot") << ", " << Fixed(r.dirt_area_m2, 2)
    << " m&sup2; in all"
    << (listed < r.dirt_spots_total ? "; the " + std::to_string(listed) + " largest" : "")
    << ", largest first, numbered as on the map.</p><table id=\"dirt-spots\"><tr>"
    << "<th class=\"n\">#</th><th>zone</th><th class=\"n\">x m</th><th class=\"n\">y m</th>"
    << "<th class=\"n\">area m&sup2;</th></tr>";
  for (const auto& s : r.dirt_spots) {
    h << "<tr><td class=\"n\">" << s.number << "</td><td>"
      << (s.zone.empty() ? std::string("-") : EscapeXml(s.zone)) << "</td><td class=\"n\">"
      << Fixed(s.x, 1) << "</td><td class=\"n\">" << Fixed(s.y, 1) << "</td><td class=\"n\">"
      << Fixed(s.area_m2, 2) << "</td></tr>";
  }
  if (r.dirt_spots_total > listed) {
    h << "<tr><td colspan=\"5\">and " << Count(r.dirt_spots_total - listed, "smaller spot")
      << ", not on the map</td></tr>";
  }
  h << "</table>\n";
}

void WriteObjects(const planning::MissionReport& r, std::ostringstream& h) {
  h << "<h2>Floor objects met</h2>";
  if (r.objects.empty()) {
    h << "<p class=\"none\">none</p>\n";
    return;
  }
  h << "<table id=\"floor-objects\"><tr><th>first seen</th><th class=\"n\">x m</th>"
    << "<th class=\"n\">y m</th><th class=\"n\">footprint m</th><th class=\"n\">height m</th>"
    << "<th class=\"n\">sightings</th></tr>";
  for (const auto& o : r.objects) {
    h << "<tr><td>" << FormatLocalClock(r.site.timezone, o.first_t) << "</td><td class=\"n\">"
      << Fixed(o.x, 1) << "</td><td class=\"n\">" << Fixed(o.y, 1) << "</td><td class=\"n\">"
      << Fixed(o.width, 2) << " &times; " << Fixed(o.length, 2) << "</td><td class=\"n\">"
      << Fixed(o.height, 2) << "</td><td class=\"n\">" << o.sightings << "</td></tr>";
  }
  h << "</table>\n";
}

void WriteRolling(const planning::MissionReport& r, std::ostringstream& h) {
  const auto& m = r.summary.mission;
  const std::optional<double> end = m.end_t ? m.end_t : m.start_t;
  h << "<h2>" << EscapeXml(r.site.name) << ", the last 30 days"
    << (end ? " to " + FormatLocalDay(r.site.timezone, *end) : std::string()) << "</h2>"
    << "<table class=\"summary\"><tr><th>missions</th><td class=\"n\">" << r.rolling.missions
    << "</td></tr><tr><th>floor swept</th><td class=\"n\">" << Fixed(r.rolling.covered_m2, 0)
    << " m&sup2;</td></tr><tr><th>dirt spots found</th><td class=\"n\">" << r.rolling.dirt_spots
    << "</td></tr><tr><th>people met</th><td class=\"n\">" << r.rolling.people_met
    << "</td></tr></table>\n";
}

}  // namespace

std::string MissionReportHtml(mapstore::MapStore& store, const planning::MissionReport& r) {
  const auto& m = r.summary.mission;
  const auto walls = store.GetStaticMap(m.site_id);
  const MapRaster floor = walls ? StaticMapRaster(*walls, kFloor, kWall) : MapRaster{};
  const MapRaster walls_only =
      walls ? StaticMapRaster(*walls, kClear, kWallOverPeople) : MapRaster{};
  const MapRaster coverage =
      CoverageRaster(r, store.ReadMissionLayer(m.id, maps::StoredLayer::kDirtState));
  const PeopleLayer people = RenderPeople(store, r);
  // One frame for both maps, so that a place is at the same spot on each.
  MapBounds bounds = floor.bounds;
  bounds.Include(coverage.bounds);
  bounds.Include(people.raster.bounds);
  for (const auto& z : r.zones) {
    if (z.polygon.empty()) continue;
    MapBounds b{z.polygon[0].x, z.polygon[0].y, z.polygon[0].x, z.polygon[0].y};
    for (const auto& p : z.polygon) {
      b = {std::min(b.x0, p.x), std::min(b.y0, p.y), std::max(b.x1, p.x), std::max(b.y1, p.y)};
    }
    bounds.Include(b);
  }
  std::ostringstream h;
  h << PageHead(r.site.name + ", mission " + m.id +
                    (m.start_t ? ", " + FormatLocalDay(r.site.timezone, *m.start_t) : ""),
                r.site);
  WriteHeader(r, h);
  h << "<h2>Coverage and dirt</h2>" << CoverageSection(r, floor, coverage, bounds);
  WriteZones(r, h);
  WriteDirtSpots(r, h);
  WriteObjects(r, h);
  h << "<h2>People during the mission</h2>" << PeopleSection(r, people, walls_only, bounds);
  WriteRolling(r, h);
  h << "</body></html>\n";
  return h.str();
}

ReportIndexEntry IndexEntryOf(const planning::MissionReport& r) {
  const auto& m = r.summary.mission;
  return {m.id,         m.robot,      m.start_t,          m.end_t,
          r.duration_s, r.covered_m2, r.dirt_spots_total, r.people_met};
}

std::string ReportIndexHtml(const maps::Site& site, const std::string& local_date,
                            const std::vector<ReportIndexEntry>& entries) {
  std::ostringstream h;
  h << PageHead(site.name + ", " + local_date + ": mission reports", site) << "<h1>"
    << EscapeXml(site.name) << ", " << EscapeXml(local_date) << "</h1>\n<p class=\"sub\">"
    << "Mission reports of the day. Times are local to the site (" << EscapeXml(site.timezone)
    << ") with their offset from UTC.</p>\n";
  if (entries.empty()) {
    h << "<p class=\"none\">none: no mission started and ended that day</p>\n</body></html>\n";
    return h.str();
  }
  h << "<table id=\"missions\"><tr><th>mission</th><th>robot</th><th>start</th><th>end</th>"
    << "<th class=\"n\">duration</th><th class=\"n\">swept m&sup2;</th>"
    << "<th class=\"n\">dirt spots</th><th class=\"n\">people met</th></tr>\n";
  for (const auto& e : entries) {
    h << "<tr><td><a href=\"" << EscapeXml(UrlPathSegment(e.mission)) << ".html\">"
      << EscapeXml(e.mission) << "</a></td><td>" << EscapeXml(e.robot) << "</td><td>"
      << LocalOr(site, e.start_t, "-") << "</td><td>" << LocalOr(site, e.end_t, "-")
      << "</td><td class=\"n\">" << (e.start_t && e.end_t ? DurationText(e.duration_s) : "-")
      << "</td><td class=\"n\">" << Fixed(e.covered_m2, 0) << "</td><td class=\"n\">"
      << e.dirt_spots << "</td><td class=\"n\">" << e.people_met << "</td></tr>\n";
  }
  h << "</table>\n</body></html>\n";
  return h.str();
}

}  // namespace cleanmap::api

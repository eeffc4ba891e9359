#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "api/heatmap_png.h"
#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "common/time_format.h"
#include "maps/time_slots.h"
#include "mapstore/limits.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

struct Selection {
  maps::Site site;
  maps::LayerName layer = maps::LayerName::kPresence;
  mapstore::LayerSelector selector;
  json selector_json;
  std::string cache_key;  // identifies the selection (not the data version)
  int64_t data_version = 0;
};

Selection Select(ApiContext& context, const ApiRequest& r) {
  Selection s;
  const SiteSnapshot snapshot = context.sites.Get(r.path_params.at("site"));
  s.site = snapshot.site;
  s.data_version = snapshot.data_version;
  const std::string& layer = r.path_params.at("layer");
  const auto name = maps::ParseLayerName(layer);
  if (!name) {
    throw ApiError(404, "Not found",
                   "no layer '" + layer +
                       "'; layers are passes, person_seconds, observed_seconds, presence, dirt, "
                       "dirt_observed, dirt_dirty, dirt_score",
                   "layer-not-found");
  }
  s.layer = *name;
  const auto slot = r.Query("slot");
  const auto mission = r.Query("mission");
  const auto at = r.Query("at");
  if (slot.has_value() + mission.has_value() + at.has_value() != 1) {
    throw InvalidInput(
        "give exactly one of ?slot=LABEL (e.g. mon-08, or now), ?mission=ID or ?at=TIME "
        "(a prediction of the presence layer)");
  }
  const auto model_name = r.Query("model");
  if (model_name && !at) throw InvalidInput("?model= goes with ?at=");
  if (at) {
    const auto t = ParseInstant(*at);
    if (!t || !mapstore::ValidInstant(*t)) {
      throw InvalidInput("?at= must be an RFC 3339 time or Unix seconds, got '" + *at + "'");
    }
    if (s.layer != maps::LayerName::kPresence) {
      throw InvalidInput("?at= predicts the presence layer only");
    }
    auto model_kind = maps::CellPresenceModel::kBest;
    if (model_name) {
      const auto parsed = maps::ParseCellPresenceModel(*model_name);
      if (!parsed)
        throw InvalidInput("?model= is histogram, fremen or best, not '" + *model_name + "'");
      model_kind = *parsed;
    }
    s.selector = mapstore::LayerSelector::At(*t, model_kind);
    const char* model = ToString(model_kind);
    s.selector_json = {{"at", FormatRfc3339(*t)}, {"model", model}};
    s.cache_key = "at=" + std::to_string(*t) + "&model=" + model;
    return s;
  }
  if (slot) {
    const maps::SlotScheme scheme(s.site.timezone, s.site.slot_minutes);
    std::optional<int> index;
    if (*slot == "now") {
      index = scheme.SlotAt(context.clock->Now());
    } else {
      index = scheme.ParseLabel(*slot);
    }
    if (!index) {
      throw InvalidInput("unknown slot '" + *slot + "' for this site (expected e.g. " +
                         scheme.Label(0) + " .. " + scheme.Label(scheme.slot_count() - 1) +
                         ", or now)");
    }
    s.selector = mapstore::LayerSelector::Slot(*index);
    s.selector_json = {{"slot", scheme.Label(*index)}};
    s.cache_key = "slot=" + std::to_string(*index);
  } else {
    s.selector = mapstore::LayerSelector::Mission(*mission);
    s.selector_json = {{"mission", *mission}};
    s.cache_key = "mission=" + *mission;
  }
  return s;
}

std::optional<double> OptionalNumber(const ApiRequest& r, const std::string& name) {
  const auto text = r.Query(name);
  if (!text) return std::nullopt;
  double v = 0;
  const auto [ptr, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
  if (ec != std::errc() || ptr != text->data() + text->size() || !std::isfinite(v)) {
    throw InvalidInput("?" + name + "= must be a finite number, got '" + *text + "'");
  }
  return v;
}

const char* UnitOf(maps::LayerName layer, bool per_mission) {
  switch (layer) {
    case maps::LayerName::kPasses:
      return "trajectories";
    case maps::LayerName::kPersonSeconds:
    case maps::LayerName::kObservedSeconds:
      return "s";
    case maps::LayerName::kPresence:
      return "people";
    case maps::LayerName::kDirt:
      return per_mission ? "state (1 dirty, 0 clean)" : "fraction of missions dirty";
    case maps::LayerName::kDirtObserved:
    case maps::LayerName::kDirtDirty:
      return "missions";
    case maps::LayerName::kDirtScore:
      return "score";
  }
  return "";
}

json GridMetadata(const Selection& s, geometry::CellIndex min_cell, int width, int height) {
  const geometry::GridGeometry geometry(s.site.cell_size);
  const geometry::Position origin = geometry.CellOrigin(min_cell);
  json j = {{"site", s.site.id},
            {"layer", std::string(ToString(s.layer))},
            {"unit", UnitOf(s.layer, s.selector.mission_id() != nullptr)},
            {"frame", "map"},
            {"cell_size", s.site.cell_size},
            {"origin", {{"x", origin.x}, {"y", origin.y}}},
            {"min_cell", {{"i", min_cell.i}, {"j", min_cell.j}}},
            {"width", width},
            {"height", height}};
  j.update(s.selector_json);
  return j;
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string Hex64(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

bool IsDirtLayer(maps::LayerName layer) {
  return layer == maps::LayerName::kDirt || layer == maps::LayerName::kDirtObserved ||
         layer == maps::LayerName::kDirtDirty || layer == maps::LayerName::kDirtScore;
}

// The widest of the default colour scales over the site's week of slots, so that one colour
// means one value whichever hour is shown. Computed once per data version (one layer query per
// slot), kept beside the rendered heatmaps.
ValueRange WeekRange(ApiContext& context, const Selection& s) {
  const std::string key = "week-range|" + s.site.id + "|" + std::string(ToString(s.layer));
  const std::string version = std::to_string(s.data_version);
  if (const auto cached = context.heatmaps.Find(key); cached && cached->etag == version) {
    const json range = json::parse(cached->metadata_json);
    return {range.at(0).get<double>(), range.at(1).get<double>()};
  }
  const maps::SlotScheme scheme(s.site.timezone, s.site.slot_minutes);
  ValueRange week{0.0, 0.0};
  for (int slot = 0; slot < scheme.slot_count(); ++slot) {
    const maps::TiledLayer layer =
        context.presence.Query(s.site.id, s.layer, mapstore::LayerSelector::Slot(slot));
    if (layer.tiles().empty()) continue;
    const ValueRange range = DefaultValueRange(layer);
    week = {std::min(week.min, range.min), std::max(week.max, range.max)};
  }
  if (!(week.max > week.min)) week.max = week.min + 1.0;
  auto entry = std::make_shared<RenderedHeatmap>();
  entry->etag = version;
  entry->metadata_json = json::array({week.min, week.max}).dump();
  context.heatmaps.Put(key, entry);
  return week;
}

HeatmapOptions ParseHeatmapOptions(ApiContext& context, const ApiRequest& r, const Selection& s) {
  HeatmapOptions options;
  if (const auto scale = OptionalNumber(r, "scale")) {
    if (*scale != std::floor(*scale)) throw InvalidInput("?scale= must be a whole number");
    options.scale = static_cast<int>(*scale);
  }
  options.colormap = IsDirtLayer(s.layer) ? Colormap::kYlOrBr : Colormap::kViridis;
  if (const auto name = r.Query("colormap")) {
    const auto colormap = ParseColormap(*name);
    if (!colormap) throw InvalidInput("?colormap= is viridis or ylorbr, not '" + *name + "'");
    options.colormap = *colormap;
  }
  options.value_min = OptionalNumber(r, "min");
  options.value_max = OptionalNumber(r, "max");
  const std::string range = r.Query("range").value_or("selection");
  if (range == "week") {
    if (s.selector.slot() == nullptr) throw InvalidInput("?range=week goes with ?slot=");
    const ValueRange week = WeekRange(context, s);
    if (!options.value_min) options.value_min = week.min;
    if (!options.value_max) options.value_max = week.max;
  } else if (range != "selection") {
    throw InvalidInput("?range= is selection (the default) or week, not '" + range + "'");
  }
  options.max_pixels = static_cast<int>(context.config.max_heatmap_pixels);
  return options;
}

ApiResponse HeatmapResponse(ApiContext& context, const ApiRequest& r, bool want_png) {
  const Selection s = Select(context, r);
  const HeatmapOptions options = ParseHeatmapOptions(context, r, s);
  const int64_t version = s.data_version;
  const std::string key = s.site.id + "|" + std::string(ToString(s.layer)) + "|" + s.cache_key +
                          "|" + std::to_string(options.scale) + "|" + ToString(options.colormap) +
                          "|" + r.Query("min").value_or("") + "|" + r.Query("max").value_or("") +
                          "|" + r.Query("range").value_or("");
  const std::string etag =
      "\"v" + std::to_string(version) + "-" + Hex64(std::hash<std::string>{}(key)) + "\"";
  auto rendered = context.heatmaps.Find(key);
  if (!rendered || rendered->etag != etag) {
    const geometry::GridGeometry geometry(s.site.cell_size);
    const Heatmap map =
        RenderHeatmap(context.presence.Query(s.site.id, s.layer, s.selector), geometry, options);
    json meta = GridMetadata(s, map.min_cell, map.width_cells, map.height_cells);
    meta["scale"] = options.scale;
    meta["colormap"] = ToString(options.colormap);
    meta["colormap_stops"] = ColormapStops(options.colormap, 9);
    meta["range"] = r.Query("range").value_or("selection");
    meta["value_min"] = map.value_min;
    meta["value_max"] = map.value_max;
    meta["known_cells"] = map.known_cells;
    meta["rows"] = "row 0 of the image is the northernmost (largest y) row of cells";
    auto fresh = std::make_shared<RenderedHeatmap>();
    fresh->etag = etag;
    fresh->png = map.png;
    fresh->metadata_json = meta.dump();
    const geometry::Position origin = geometry.CellOrigin(map.min_cell);
    fresh->headers = {{"X-Cleanmap-Origin-X", Number(origin.x)},
                      {"X-Cleanmap-Origin-Y", Number(origin.y)},
                      {"X-Cleanmap-Cell-Size", Number(s.site.cell_size)},
                      {"X-Cleanmap-Width", std::to_string(map.width_cells)},
                      {"X-Cleanmap-Height", std::to_string(map.height_cells)},
                      {"X-Cleanmap-Value-Min", Number(map.value_min)},
                      {"X-Cleanmap-Value-Max", Number(map.value_max)}};
    context.heatmaps.Put(key, fresh);
    rendered = fresh;
  }
  ApiResponse response;
  response.headers = rendered->headers;
  response.headers.emplace_back("ETag", rendered->etag);
  response.headers.emplace_back("Cache-Control", "private, max-age=0, must-revalidate");
  const auto if_none_match = r.Header("if-none-match");
  if (if_none_match && (*if_none_match == rendered->etag || *if_none_match == "*")) {
    response.status = 304;
    response.content_type.clear();
    return response;
  }
  if (want_png) {
    response.content_type = "image/png";
    response.body = rendered->png;
  } else {
    response.body = rendered->metadata_json;
  }
  return response;
}

}  // namespace

void AddLayerRoutes(Router& router, ApiContext& context) {
  router.Add(
      {"GET", "/api/v1/sites/{site}/layers/{layer}", kReaders, 0, [&context](const ApiRequest& r) {
         const Selection s = Select(context, r);
         const maps::TiledLayer values = context.presence.Query(s.site.id, s.layer, s.selector);
         const geometry::GridGeometry geometry(s.site.cell_size);
         geometry::CellIndex lo{std::numeric_limits<int32_t>::max(),
                                std::numeric_limits<int32_t>::max()};
         geometry::CellIndex hi{std::numeric_limits<int32_t>::min(),
                                std::numeric_limits<int32_t>::min()};
         if (const auto bbox = r.Query("bbox")) {
           double v[4];
           int n = 0;
           const char* p = bbox->data();
           const char* end = bbox->data() + bbox->size();
           while (n < 4 && p < end) {
             const auto [next, ec] = std::from_chars(p, end, v[n]);
             if (ec != std::errc() || !std::isfinite(v[n])) break;
             ++n;
             p = next < end && *next == ',' ? next + 1 : next;
           }
           if (n != 4 || p != end || v[2] <= v[0] || v[3] <= v[1]) {
             throw InvalidInput("?bbox= must be xmin,ymin,xmax,ymax in metres");
           }
           lo = geometry.CellOf({v[0], v[1]});
           hi = geometry.CellOf({v[2], v[3]});
         } else {
           for (const auto& [t, tile] : values.tiles()) {
             for (int k = 0; k < geometry::kCellsPerTile; ++k) {
               if (std::isnan(tile[k])) continue;
               const auto c = geometry::GridGeometry::CellAt(t, k);
               lo = {std::min(lo.i, c.i), std::min(lo.j, c.j)};
               hi = {std::max(hi.i, c.i), std::max(hi.j, c.j)};
             }
           }
           if (lo.i > hi.i) lo = hi = {0, 0};
         }
         const int64_t width = int64_t{hi.i} - lo.i + 1, height = int64_t{hi.j} - lo.j + 1;
         const int64_t limit = context.config.max_layer_cells;
         // Each side first: a clamped bbox can span 2^32 cells, whose square overflows.
         if (width > limit || height > limit || width * height > limit) {
           throw ApiError(422, "Too many cells",
                          "the layer spans " + std::to_string(width) + "x" +
                              std::to_string(height) + " cells, more than " +
                              std::to_string(context.config.max_layer_cells) +
                              "; ask for a part with ?bbox=xmin,ymin,xmax,ymax");
         }
         json j = GridMetadata(s, lo, static_cast<int>(width), static_cast<int>(height));
         j["rows"] =
             "values[r][c] is cell (min_cell.i + c, min_cell.j + r): row 0 is the "
             "southernmost";
         json rows = json::array();
         for (int64_t jj = 0; jj < height; ++jj) {
           json row = json::array();
           for (int64_t ii = 0; ii < width; ++ii) {
             const double v =
                 values.Get({static_cast<int32_t>(lo.i + ii), static_cast<int32_t>(lo.j + jj)});
             row.push_back(std::isnan(v) ? json(nullptr) : json(v));
           }
           rows.push_back(std::move(row));
         }
         j["values"] = std::move(rows);
         return JsonResponse(j);
       }});
  router.Add({"GET", "/api/v1/sites/{site}/heatmaps/{layer}.png", kReaders, 0,
              [&context](const ApiRequest& r) { return HeatmapResponse(context, r, true); }});
  router.Add({"GET", "/api/v1/sites/{site}/heatmaps/{layer}.json", kReaders, 0,
              [&context](const ApiRequest& r) { return HeatmapResponse(context, r, false); }});
}

}  // namespace cleanmap::api

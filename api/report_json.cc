#include "api/report_json.h"

#include <cmath>

#include "api/json_body.h"
#include "api/site_locale.h"
#include "common/time_format.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

json NumberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The instant in the site's local time with its offset (RFC 3339 still), beside the UTC field.
json LocalOrNull(const std::string& timezone, const std::optional<double>& t) {
  return t ? json(FormatLocalRfc3339(timezone, *t)) : json(nullptr);
}

}  // namespace

json MissionReportToJson(const planning::MissionReport& r) {
  json zones = json::array();
  for (const auto& z : r.zones) {
    zones.push_back({{"zone", z.zone},
                     {"area_m2", z.area_m2},
                     {"covered_m2", z.covered_m2},
                     {"missed_m2", z.missed_m2},
                     {"covered_fraction", z.area_m2 > 0 ? z.covered_m2 / z.area_m2 : 0.0}});
  }
  json spots = json::array();
  for (const auto& s : r.dirt_spots) {
    spots.push_back({{"number", s.number},
                     {"x", s.x},
                     {"y", s.y},
                     {"area_m2", s.area_m2},
                     {"cells", s.cells},
                     {"zone", s.zone.empty() ? json(nullptr) : json(s.zone)}});
  }
  json objects = json::array();
  for (const auto& o : r.objects) {
    objects.push_back({{"x", o.x},
                       {"y", o.y},
                       {"width_m", o.width},
                       {"length_m", o.length},
                       {"height_m", o.height},
                       {"sightings", o.sightings},
                       {"first_seen", FormatRfc3339(o.first_t)},
                       {"first_seen_local", FormatLocalRfc3339(r.site.timezone, o.first_t)}});
  }
  const auto& m = r.summary.mission;
  return {{"mission", m.id},
          {"site", m.site_id},
          {"site_name", r.site.name},
          {"robot", m.robot},
          {"timezone", r.site.timezone},
          {"start", InstantToJson(m.start_t)},
          {"end", InstantToJson(m.end_t)},
          {"start_local", LocalOrNull(r.site.timezone, m.start_t)},
          {"end_local", LocalOrNull(r.site.timezone, m.end_t)},
          {"duration_s", r.duration_s},
          {"path_length_m", r.path_length_m},
          {"covered_m2", r.covered_m2},
          {"zones", zones},
          {"dirt_spots", spots},
          {"dirt_spots_total", r.dirt_spots_total},
          {"dirt_area_m2", r.dirt_area_m2},
          {"floor_objects", objects},
          {"people",
           {{"met", r.people_met},
            {"met_range_m", r.met_range_m},
            {"closest_approach_m", NumberOrNull(r.closest_approach_m)}}},
          {"site_last_30_days",
           {{"missions", r.rolling.missions},
            {"covered_m2", r.rolling.covered_m2},
            {"dirt_spots", r.rolling.dirt_spots},
            {"people_met", r.rolling.people_met}}}};
}

}  // namespace cleanmap::api

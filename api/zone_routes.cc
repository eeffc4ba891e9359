#include <charconv>
#include <chrono>
#include <cmath>
#include <sstream>

#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "common/time_format.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

json ScoresToJson(const planning::PresenceModelScores& s) {
  auto error = [](const planning::PredictionError& e) {
    return json{{"mae", e.mae}, {"rmse", e.rmse}};
  };
  return {{"train_samples", s.train_samples}, {"held_out_samples", s.test_samples},
          {"static", error(s.static_mean)},   {"histogram", error(s.histogram)},
          {"fremen", error(s.fremen)},        {"fremen_order", s.fremen_order}};
}

double QueryInstant(const ApiRequest& r, const std::string& name, double fallback) {
  const auto text = r.Query(name);
  if (!text) return fallback;
  const auto t = ParseInstant(*text);
  if (!t) throw InvalidInput("?" + name + "= must be an RFC 3339 time, got '" + *text + "'");
  return *t;
}

std::string SlotLabels(const maps::SlotScheme& slots, double t0, double t1) {
  std::string labels;
  slots.ForEachPiece(t0, t1, [&](int slot, double, double) {
    const std::string label = slots.Label(slot);
    if (labels.empty() || labels.rfind(label) != labels.size() - label.size()) {
      labels += (labels.empty() ? "" : ",") + label;
    }
  });
  return labels;
}

// Start times for cleaning a zone, ranked by the people expected then.
ApiResponse WhenToCleanRoute(ApiContext& context, const ApiRequest& r) {
  const std::string& site = r.path_params.at("site");
  const auto model = context.models.Get(site, context.sites.Get(site).data_version);
  planning::CleaningWindowQuery q;
  const auto zone = r.Query("zone");
  if (!zone) throw InvalidInput("?zone=NAME is required");
  q.zone = *zone;
  q.duration_s = QueryDuration(r, "duration", 3600);
  q.step_s = QueryDuration(r, "step", 900);
  q.from = QueryInstant(r, "from",
                        std::ceil(context.clock->Now() / q.step_s) * q.step_s);  // next whole step
  q.to = QueryInstant(r, "to", q.from + 86400);
  if (const auto limit = r.Query("limit")) {
    int n = 0;
    const auto [p, ec] = std::from_chars(limit->data(), limit->data() + limit->size(), n);
    if (ec != std::errc() || p != limit->data() + limit->size() || n < 1 || n > 1000) {
      throw InvalidInput("?limit= must be an integer from 1 to 1000");
    }
    q.limit = static_cast<size_t>(n);
  }
  json candidates = json::array();
  const auto windows = planning::WhenToClean(*model, q);  // NotFound for an unknown zone
  const planning::ZoneModel* zone_model = model->FindZone(q.zone);
  for (const auto& w : windows) {
    candidates.push_back({{"start", FormatRfc3339(w.start)},
                          {"end", FormatRfc3339(w.end)},
                          {"slots", SlotLabels(model->slots, w.start, w.end)},
                          {"expected_people", w.expected_people},
                          {"expected_person_seconds", w.expected_person_seconds},
                          {"observed_fraction", w.observed_fraction},
                          {"observed_seconds_per_cell", w.observed_seconds_per_cell},
                          {"assumed_seconds", w.assumed_seconds},
                          {"pooled_seconds", w.pooled_seconds},
                          {"has_data", w.has_data},
                          {"confidence", w.confidence},
                          {"model", ToString(w.model)}});
  }
  return JsonResponse({{"site", model->site.id},
                       {"zone", q.zone},
                       {"duration_s", q.duration_s},
                       {"from", FormatRfc3339(q.from)},
                       {"to", FormatRfc3339(q.to)},
                       {"model", ToString(zone_model->presence_model)},
                       {"model_scores", ScoresToJson(zone_model->scores)},
                       {"candidates", candidates}});
}

// Zones ranked by expected dirt and few people, wet or dry.
ApiResponse WhereToCleanRoute(ApiContext& context, const ApiRequest& r) {
  const std::string& site = r.path_params.at("site");
  const auto model = context.models.Get(site, context.sites.Get(site).data_version);
  const double at = QueryInstant(r, "at", context.clock->Now());
  const double duration = QueryDuration(r, "duration", 3600);
  json zones = json::array();
  for (const auto& a :
       planning::WhereToClean(*model, at, duration, context.config.RulesFor(site))) {
    zones.push_back({{"zone", a.zone},
                     {"score", a.score},
                     {"dirty_fraction", a.dirty_fraction},
                     {"expected_dirty_m2", a.expected_dirty_m2},
                     {"expected_people", a.expected_people},
                     {"observed_fraction", a.observed_fraction},
                     {"dirt_known", a.dirt_known},
                     {"dirt_from_whole_week", a.dirt_from_whole_week},
                     {"model", ToString(a.model)},
                     {"method", a.wet ? "wet" : "dry"},
                     {"reason", a.reason}});
  }
  return JsonResponse({{"site", model->site.id},
                       {"at", FormatRfc3339(at)},
                       {"duration_s", duration},
                       {"slots", SlotLabels(model->slots, at, at + duration)},
                       {"zones", zones}});
}

}  // namespace

void AddZoneRoutes(Router& router, ApiContext& context) {
  mapstore::MapStore& store = context.store;

  router.Add({"GET", "/api/v1/sites/{site}/zones", kReaders, 0, [&store](const ApiRequest& r) {
                json zones = json::array();
                for (const auto& z : store.ListZones(r.path_params.at("site"))) {
                  zones.push_back(ZoneToJson(z));
                }
                return JsonResponse({{"zones", zones}});
              }});
  router.Add({"POST", "/api/v1/sites/{site}/zones", kOperators, 0, [&store](const ApiRequest& r) {
                const std::string& site = r.path_params.at("site");
                const maps::Zone zone = ParseZone(ParseJsonBody(r));
                bool existed = false;
                for (const auto& z : store.ListZones(site))
                  existed = existed || z.name == zone.name;
                store.PutZone(site, zone);
                return JsonResponse(ZoneToJson(zone), existed ? 200 : 201);
              }});
  router.Add(
      {"DELETE", "/api/v1/sites/{site}/zones/{zone}", kOperators, 0, [&store](const ApiRequest& r) {
         const std::string& site = r.path_params.at("site");
         const std::string& zone = r.path_params.at("zone");
         if (!store.DeleteZone(site, zone)) {
           throw NotFound("no zone '" + zone + "' at site '" + site + "'", "zone-not-found");
         }
         ApiResponse response;
         response.status = 204;
         response.content_type.clear();
         return response;
       }});

  router.Add({"GET", "/api/v1/sites/{site}/when-to-clean", kReaders, 0,
              [&context](const ApiRequest& r) { return WhenToCleanRoute(context, r); }});
  router.Add({"GET", "/api/v1/sites/{site}/where-to-clean", kReaders, 0,
              [&context](const ApiRequest& r) { return WhereToCleanRoute(context, r); }});
}

}  // namespace cleanmap::api

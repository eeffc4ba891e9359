#include <openssl/rand.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "common/time_format.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

// m-YYYYMMDDTHHMMSSZ-xxxxxx: sortable by creation and unique without coordination.
std::string NewMissionId(double now) {
  std::string stamp = FormatRfc3339(std::floor(now));
  std::string compact;
  for (char c : stamp) {
    if (c != '-' && c != ':') compact += c;
  }
  unsigned char bytes[3];
  RAND_bytes(bytes, sizeof bytes);
  char suffix[8];
  std::snprintf(suffix, sizeof suffix, "%02x%02x%02x", bytes[0], bytes[1], bytes[2]);
  return "m-" + compact + "-" + suffix;
}

json MissionRowToJson(const maps::Mission& m) {
  return {{"id", m.id},
          {"site", m.site_id},
          {"robot", m.robot},
          {"start", InstantToJson(m.start_t)},
          {"end", InstantToJson(m.end_t)},
          {"ended", m.ended}};
}

const std::string& MissionOf(const ApiRequest& r) { return r.path_params.at("mission"); }

// A merge patch of a stored site: `name`, `opening_hours` and `floor_image_days` change; the other
// fields may be sent as they are (a client writing back what it read) but not changed, and the data
// version that GET adds is read-only: it is ignored.
maps::Site PatchSite(maps::Site site, const json& patch) {
  if (!patch.is_object()) throw InvalidInput("the body must be an object");
  const json stored = SiteToJson(site);
  for (const auto& [key, value] : patch.items()) {
    if (key == "data_version") continue;
    if (key == "name") {
      site.name = RequireString(patch, "name", "");
    } else if (key == "opening_hours") {
      site.opening_hours = ParseOpeningHours(value);
    } else if (key == "floor_image_days") {
      site.floor_image_days = ParseFloorImageDays(patch);
    } else if (!stored.contains(key)) {
      throw InvalidInput("/" + key + " is not a field of a site");
    } else if (value != stored[key]) {
      throw Conflict("/" + key + " of a site cannot change: its layers are stored in it",
                     "site-fixed");
    }
  }
  return site;
}

void AddSiteResources(Router& router, mapstore::MapStore& store) {
  router.Add({"GET", "/api/v1/sites", kReadersAndRobots, 0, [&store](const ApiRequest& r) {
                json sites = json::array();
                for (const auto& s : store.ListSites()) {
                  if (r.principal->MayTouchSite(s.id)) sites.push_back(SiteToJson(s));
                }
                return JsonResponse({{"sites", sites}});
              }});
  router.Add({"POST", "/api/v1/sites", kOperators, 0, [&store](const ApiRequest& r) {
                const maps::Site site = ParseSite(ParseJsonBody(r));
                if (!r.principal->MayTouchSite(site.id)) {
                  throw ApiError(403, "Forbidden",
                                 "token '" + r.principal->token_name +
                                     "' is scoped to other sites than '" + site.id + "'",
                                 "out-of-scope");
                }
                store.CreateSite(site);
                ApiResponse response = JsonResponse(SiteToJson(store.GetSite(site.id)), 201);
                response.headers.emplace_back("Location", "/api/v1/sites/" + site.id);
                return response;
              }});
  router.Add({"GET", "/api/v1/sites/{site}", kReadersAndRobots, 0, [&store](const ApiRequest& r) {
                const std::string& id = r.path_params.at("site");
                json site = SiteToJson(store.GetSite(id));
                site["data_version"] = store.DataVersion(id);
                return JsonResponse(site);
              }});
  router.Add({"PATCH", "/api/v1/sites/{site}", kOperators, 0, [&store](const ApiRequest& r) {
                const std::string& id = r.path_params.at("site");
                store.UpdateSite(PatchSite(store.GetSite(id), ParseJsonBody(r)));
                json site = SiteToJson(store.GetSite(id));
                site["data_version"] = store.DataVersion(id);
                return JsonResponse(site);
              }});
}

void AddMissionResources(Router& router, ApiContext& context) {
  mapstore::MapStore& store = context.store;
  router.Add(
      {"GET", "/api/v1/sites/{site}/missions", kReadersAndRobots, 0, [&store](const ApiRequest& r) {
         json missions = json::array();
         for (const auto& m : store.ListMissions(r.path_params.at("site"))) {
           missions.push_back(MissionRowToJson(m));
         }
         return JsonResponse({{"missions", missions}});
       }});
  router.Add({"POST", "/api/v1/sites/{site}/missions", kRobots, 0,
              [&store, &context](const ApiRequest& r) {
                maps::Mission m;
                m.site_id = r.path_params.at("site");
                const json body = r.body.empty() ? json::object() : ParseJsonBody(r);
                if (!body.is_object()) throw InvalidInput("the body must be an object");
                m.id = body.contains("id") ? RequireString(body, "id", "")
                                           : NewMissionId(context.clock->Now());
                if (body.contains("robot")) m.robot = RequireString(body, "robot", "");
                // A robot token acting for one robot starts that robot's missions only.
                const std::string& acting = r.principal->robot;
                if (!acting.empty() && !m.robot.empty() && m.robot != acting) {
                  throw ApiError(403, "Forbidden",
                                 "token '" + r.principal->token_name + "' acts for robot '" +
                                     acting + "', not '" + m.robot + "'",
                                 "out-of-scope");
                }
                if (!acting.empty()) m.robot = acting;
                m.start_t = OptionalInstant(body, "start", "");
                const bool existed = store.FindMission(m.id).has_value();
                store.CreateMission(m);  // idempotent for the same id and site
                ApiResponse response =
                    JsonResponse(MissionToJson(store.GetMissionSummary(m.id)), existed ? 200 : 201);
                response.headers.emplace_back("Location", "/api/v1/missions/" + m.id);
                return response;
              }});
  router.Add(
      {"GET", "/api/v1/missions/{mission}", kReadersAndRobots, 0, [&store](const ApiRequest& r) {
         return JsonResponse(MissionToJson(store.GetMissionSummary(MissionOf(r))));
       }});
}

// What a robot reports during a mission, through the one ingest pipeline.
void AddMissionData(Router& router, ApiContext& context) {
  mapstore::MapStore& store = context.store;
  Metrics& metrics = context.metrics;
  router.Add({"POST", "/api/v1/missions/{mission}/poses", kRobots, 0,
              [&context, &metrics](const ApiRequest& r) {
                const auto poses = ParsePoses(ParseJsonBody(r));
                context.ingest.AddPoses(MissionOf(r), poses);  // returns once committed
                metrics.CountIngest("poses", static_cast<double>(poses.size()));
                return JsonResponse({{"mission", MissionOf(r)}, {"accepted", poses.size()}});
              }});
  router.Add({"POST", "/api/v1/missions/{mission}/tracks", kRobots, 0,
              [&context, &metrics](const ApiRequest& r) {
                const auto tracks = ParseTracks(ParseJsonBody(r));
                context.ingest.AddTracks(MissionOf(r), tracks);
                size_t points = 0;
                for (const auto& t : tracks) points += t.points.size();
                metrics.CountIngest("track_points", static_cast<double>(points));
                return JsonResponse({{"mission", MissionOf(r)},
                                     {"accepted_tracks", tracks.size()},
                                     {"accepted_points", points}});
              }});
  router.Add({"POST", "/api/v1/missions/{mission}/dirt", kRobots, 0,
              [&context, &metrics](const ApiRequest& r) {
                const auto dirt = ParseDirt(ParseJsonBody(r));
                context.ingest.AddDirt(MissionOf(r), dirt);
                metrics.CountIngest("dirt_observations", static_cast<double>(dirt.size()));
                return JsonResponse({{"mission", MissionOf(r)}, {"accepted", dirt.size()}});
              }});
  // The tracker's trajectories of the mission's detections and the static map its scans extended
  // are stored with the end, in one transaction: an end that is retried after a crash stores the
  // same trajectories once.
  router.Add({"POST", "/api/v1/missions/{mission}/end", kRobots, 0,
              [&store, &metrics, &context](const ApiRequest& r) {
                const json body = r.body.empty() ? json::object() : ParseJsonBody(r);
                const auto end = OptionalInstant(body, "end", "");
                if (!store.FindMission(MissionOf(r))) {
                  throw NotFound("no mission '" + MissionOf(r) + "'", "mission-not-found");
                }
                const auto tracks = context.ingest.EndMission(MissionOf(r), end);
                metrics.CountIngest("tracker_tracks", static_cast<double>(tracks.size()));
                metrics.CountMissionEnded();
                return JsonResponse(MissionToJson(store.GetMissionSummary(MissionOf(r))));
              }});
}

}  // namespace

void AddSiteRoutes(Router& router, ApiContext& context) {
  AddSiteResources(router, context.store);
  AddMissionResources(router, context);
  AddMissionData(router, context);
}

}  // namespace cleanmap::api

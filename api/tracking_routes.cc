// People detections from any configured detector, and the live tracks the tracker keeps per
// mission. Detections are committed before the tracker sees them (pipeline/mission_tracking.h).
#include <map>

#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "common/time_format.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

json LiveTrackToJson(const perception::LiveTrack& t) {
  json covariance = json::array();
  for (int i = 0; i < 4; ++i) {
    json row = json::array();
    for (int j = 0; j < 4; ++j) row.push_back(t.covariance(i, j));
    covariance.push_back(row);
  }
  return {{"id", t.id},
          {"x", t.state(0)},
          {"y", t.state(2)},
          {"vx", t.state(1)},
          {"vy", t.state(3)},
          {"position_std", std::sqrt(t.covariance(0, 0) + t.covariance(2, 2))},
          {"covariance", covariance},
          {"last_update", FormatRfc3339(t.last_update)},
          {"updates", t.updates}};
}

}  // namespace

void AddTrackingRoutes(Router& router, ApiContext& context) {
  router.Add({"POST", "/api/v1/missions/{mission}/detections", kRobots, 0,
              [&context](const ApiRequest& r) {
                const std::string& mission = r.path_params.at("mission");
                const DetectionBatch batch = ParseDetections(ParseJsonBody(r));
                context.ingest.AddDetections(mission, batch.detector, batch.detections);
                context.metrics.CountIngest("detections",
                                            static_cast<double>(batch.detections.size()));
                return JsonResponse({{"mission", mission},
                                     {"detector", batch.detector},
                                     {"accepted", batch.detections.size()}});
              }});

  router.Add({"GET", "/api/v1/missions/{mission}/tracks/live", kReadersAndRobots, 0,
              [&context](const ApiRequest& r) {
                const std::string& mission = r.path_params.at("mission");
                const auto m = context.store.FindMission(mission);
                if (!m) throw NotFound("no mission '" + mission + "'", "mission-not-found");
                json tracks = json::array();
                json body = {{"mission", mission}, {"frame", "map"}, {"ended", m->ended}};
                if (m->ended) {
                  // Its trajectories are in the mission's tracks and the human layers now.
                  body["t"] = nullptr;
                  body["tracks"] = tracks;
                  return JsonResponse(body);
                }
                const auto live = context.ingest.tracking().Live(mission);
                for (const auto& t : live.tracks) tracks.push_back(LiveTrackToJson(t));
                body["t"] = live.tracks.empty() && live.time == 0 ? json(nullptr)
                                                                  : json(FormatRfc3339(live.time));
                body["tracks"] = tracks;
                body["waiting_frames"] = live.waiting_frames;
                body["late_frames"] = live.late_frames;
                return JsonResponse(body);
              }});
}

}  // namespace cleanmap::api

// Mission reports: what a mission did and found (mapstore/mission_report.h), as JSON or HTML.
#include <cmath>

#include "api/json_body.h"
#include "api/report_html.h"
#include "api/report_json.h"
#include "api/routes.h"
#include "common/errors.h"
#include "common/time_format.h"
#include "planning/mission_report.h"

namespace cleanmap::api {

void AddReportRoutes(Router& router, ApiContext& context) {
  router.Add({"GET", "/api/v1/missions/{mission}/report.json", kReaders, 0,
              [&context](const ApiRequest& r) {
                const std::string& mission = r.path_params.at("mission");
                if (!context.store.FindMission(mission)) {
                  throw NotFound("no mission '" + mission + "'", "mission-not-found");
                }
                return JsonResponse(
                    MissionReportToJson(planning::BuildMissionReport(context.store, mission)));
              }});
  router.Add({"GET", "/api/v1/missions/{mission}/report.html", kReaders, 0,
              [&context](const ApiRequest& r) {
                const std::string& mission = r.path_params.at("mission");
                if (!context.store.FindMission(mission)) {
                  throw NotFound("no mission '" + mission + "'", "mission-not-found");
                }
                ApiResponse response;
                response.content_type = "text/html; charset=utf-8";
                response.body = MissionReportHtml(
                    context.store, planning::BuildMissionReport(context.store, mission));
                return response;
              }});
}

}  // namespace cleanmap::api

// GET /api/v1/privacy: what the server keeps of the people its robots see, and for how long, as
// this server is configured (docs/privacy.md says the same for a data-protection officer).
#include "api/json_body.h"
#include "api/routes.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

// The sites the token may see that keep their floor images, and for how many days.
json SitesKeepingFloorImages(ApiContext& context, const ApiRequest& r) {
  json sites = json::array();
  for (const maps::Site& site : context.store.ListSites()) {
    if (site.floor_image_days > 0 && r.principal->MayTouchSite(site.id)) {
      sites.push_back({{"site", site.id}, {"kept_days", site.floor_image_days}});
    }
  }
  return sites;
}

json Statement(ApiContext& context, const ApiRequest& r) {
  const double days = context.config.raw_retention_days;
  const json raw_kept = days > 0 ? json(days) : json(nullptr);
  return {
      {"forward_camera",
       {{"colour",
         "used in memory for the legs' colour histograms, then dropped: never stored, "
         "logged or answered"},
        {"depth", "used in memory; the people found in it are kept as detections"}}},
      {"floor_camera",
       {{"images",
         "used in memory; only dirt per map cell and floor objects are kept, unless a site "
         "opts in (floor_image_days): then its images are kept that many days, for operators"},
        {"sites_keeping_images", SitesKeepingFloorImages(context, r)}}},
      {"lidar_and_laser", {{"frames", "used in memory; the people found are kept as detections"}}},
      {"detections_and_trajectories",
       {{"what", "positions of people over time, per mission"},
        {"kept_days_after_mission_end", raw_kept},
        {"identity",
         "track ids are per mission (tracker-<n>) and not linked across missions; no names, "
         "faces or images"}}},
      {"aggregated_layers",
       {{"what",
         "per map cell and time slot: how long people were there, how often it was "
         "seen, dirt; not linked to any one person"},
        {"kept", "until the site is deleted"}}},
      {"access_log",
       {{"what",
         "time, method, route, status, size, duration and token name of each request; "
         "no bodies, no images"},
        {"kept",
         "written to the server's standard error: as long as whoever collects it keeps "
         "it"}}},
  };
}

}  // namespace

void AddPrivacyRoutes(Router& router, ApiContext& context) {
  router.Add({"GET", "/api/v1/privacy", kOperators, 0,
              [&context](const ApiRequest& r) { return JsonResponse(Statement(context, r)); }});
}

}  // namespace cleanmap::api

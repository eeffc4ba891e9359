#include "api/routes.h"

namespace cleanmap::api {

std::unique_ptr<Router> BuildRouter(ApiContext& context) {
  auto router =
      std::make_unique<Router>(&context.auth, &context.metrics, context.config.max_body_bytes);
  router->SetMissionOwnerLookup([&store = context.store](const std::string& id) {
    const auto mission = store.FindMission(id);
    return mission ? std::optional<MissionOwner>({mission->site_id, mission->robot}) : std::nullopt;
  });
  AddServiceRoutes(*router, context);
  AddSiteRoutes(*router, context);
  AddLayerRoutes(*router, context);
  AddZoneRoutes(*router, context);
  AddPerceptionRoutes(*router, context);
  AddTrackingRoutes(*router, context);
  AddFloorRoutes(*router, context);
  AddLaserRoutes(*router, context);
  AddRgbdRoutes(*router, context);
  AddFloorImageRoutes(*router, context);
  AddPrivacyRoutes(*router, context);
  AddReportRoutes(*router, context);
  AddStaticMapRoutes(*router, context);
  AddModelRoutes(*router, context);
  AddScheduleRoutes(*router, context);
  return router;
}

}  // namespace cleanmap::api

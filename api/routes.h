// Every REST route of cleanmap, registered on one Router. Each group lives in its own file.
#pragma once

#include <memory>

#include "api/api_context.h"
#include "api/router.h"

namespace cleanmap::api {

// Who may call what: viewers read, operators read and edit zones and sites, robots ingest.
inline const std::set<Role> kReaders = {Role::kViewer, Role::kOperator};
inline const std::set<Role> kReadersAndRobots = {Role::kViewer, Role::kOperator, Role::kRobot};
inline const std::set<Role> kOperators = {Role::kOperator};
inline const std::set<Role> kRobots = {Role::kRobot};

void AddServiceRoutes(Router& router, ApiContext& context);     // health, readiness, metrics, spec
void AddSiteRoutes(Router& router, ApiContext& context);        // sites, missions and ingest
void AddLayerRoutes(Router& router, ApiContext& context);       // layer grids and heatmap PNGs
void AddZoneRoutes(Router& router, ApiContext& context);        // zones, when and where to clean
void AddPerceptionRoutes(Router& router, ApiContext& context);  // lidar frames and detectors
void AddTrackingRoutes(Router& router, ApiContext& context);    // detections and live tracks
void AddFloorRoutes(Router& router, ApiContext& context);       // floor RGB-D frames
void AddLaserRoutes(Router& router, ApiContext& context);       // 2D laser scans (legs)
void AddRgbdRoutes(Router& router, ApiContext& context);        // forward RGB-D frames
void AddFloorImageRoutes(Router& router, ApiContext& context);  // floor images a site keeps
void AddPrivacyRoutes(Router& router, ApiContext& context);     // what is kept of people
void AddReportRoutes(Router& router, ApiContext& context);      // mission reports
void AddStaticMapRoutes(Router& router, ApiContext& context);   // the site's static map
void AddModelRoutes(Router& router, ApiContext& context);       // classifier versions, learning
void AddScheduleRoutes(Router& router, ApiContext& context);    // day plans, calendar feeds

std::unique_ptr<Router> BuildRouter(ApiContext& context);

// The OpenAPI 3.1 description of the routes above (api/openapi.yaml, compiled in).
extern const char* const kOpenApiYaml;

}  // namespace cleanmap::api

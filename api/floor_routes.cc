// The floor RGB-D pipeline over HTTP: a stateless route that answers for one frame in the camera
// frame, and the mission route that stores what a frame saw (dirt per map cell, floor objects,
// the robot pose) in one transaction. What a frame upload holds: api/floor_upload.h.
#include "api/floor_upload.h"
#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "common/time_format.h"
#include "perception/floor/floor_json.h"

namespace cleanmap::api {

using nlohmann::json;

void AddFloorRoutes(Router& router, ApiContext& context) {
  router.Add({"POST", "/api/v1/perception/floor", kRobots, context.config.max_frame_bytes,
              [&context](const ApiRequest& r) {
                const FloorUpload f = ParseFloorUpload(r, context.ingest.config().floor);
                const auto result = perception::ProcessFloorFrame(f.frame, f.config);
                return JsonResponse(
                    perception::FloorResultToJson(result, f.config.dirt, /*in_map=*/false));
              }});

  router.Add(
      {"POST", "/api/v1/missions/{mission}/frames/floor", kRobots, context.config.max_frame_bytes,
       [&context](const ApiRequest& r) {
         const std::string& mission = r.path_params.at("mission");
         FloorUpload f = ParseFloorUpload(r, context.ingest.config().floor);
         const double t = RequireInstant(f.metadata, "t", "/metadata");
         if (!f.metadata.contains("pose")) throw InvalidInput("/metadata/pose is missing");
         const json& pose = f.metadata["pose"];
         f.frame.pose = {RequireNumber(pose, "x", "/metadata/pose"),
                         RequireNumber(pose, "y", "/metadata/pose"),
                         RequireNumber(pose, "yaw", "/metadata/pose")};
         // The PNGs as sent: the store keeps them if the site does (maps::Site::floor_image_days).
         pipeline::FloorPngs pngs{r.parts.at("color").content, r.parts.at("depth").content};
         const auto frame =
             context.ingest.FloorFrame(mission, t, f.frame, f.config.intrinsics, std::move(pngs));
         const auto& result = frame.result;  // committed
         context.metrics.CountIngest("floor_frames", 1);
         context.metrics.CountIngest("dirt_observations", static_cast<double>(result.cells.size()));
         json body = perception::FloorResultToJson(result, f.config.dirt, /*in_map=*/true);
         body["mission"] = mission;
         body["t"] = FormatRfc3339(t);
         return JsonResponse(body);
       }});
}

}  // namespace cleanmap::api

// The floor RGB-D pipeline over HTTP: a stateless route that answers for one frame in the camera
// frame, and the mission route that stores what a frame saw (dirt per map cell, floor objects,
// the robot pose) in one transaction. What a frame upload holds: api/floor_upload.h.
#include "api/floor_upload.h"
#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "mapstore/time_format.h"
#include "perception/floor/floor_json.h"

namespace cleanmap::api {

using nlohmann::json;

void AddFloorRoutes(Router& router, ApiContext& context) {
  router.Add({"POST", "/api/v1/perception/floor", kRobots, context.config.max_frame_bytes,
              [&context](const ApiRequest& r) {
                const FloorUpload f = ParseFloorUpload(r, context.config.floor);
                const auto result = perception::ProcessFloorFrame(f.frame, f.config);
                return JsonResponse(
                    perception::FloorResultToJson(result, f.config.dirt, /*in_map=*/false));
              }});

  router.Add({"POST", "/api/v1/missions/{mission}/frames/floor", kRobots,
              context.config.max_frame_bytes, [&context](const ApiRequest& r) {
                const std::string& mission = r.path_params.at("mission");
                FloorUpload f = ParseFloorUpload(r, context.config.floor);
                const double t = RequireInstant(f.metadata, "t", "/metadata");
                if (!f.metadata.contains("pose")) throw InvalidInput("/metadata/pose is missing");
                const json& pose = f.metadata["pose"];
                f.frame.pose = {RequireNumber(pose, "x", "/metadata/pose"),
                                RequireNumber(pose, "y", "/metadata/pose"),
                                RequireNumber(pose, "yaw", "/metadata/pose")};
                const auto m = context.store.FindMission(mission);
                if (!m) throw NotFound("no mission '" + mission + "'");
                f.config.cell_size_m = context.sites.Get(m->site_id).site.cell_size;
                const auto result = perception::ProcessFloorFrame(f.frame, f.config);
                std::vector<mapstore::DirtObservation> cells;
                for (const auto& c : result.cells) cells.push_back({t, c.x, c.y, c.score, c.dirty});
                std::vector<mapstore::FloorObjectSighting> objects;
                for (const auto& o : result.objects) {
                  objects.push_back({t, o.x, o.y, o.width_m, o.length_m, o.height_m});
                }
                context.store.AddFloorFrame(mission,
                                            {t, f.frame.pose.x, f.frame.pose.y, f.frame.pose.yaw},
                                            cells, objects);  // committed here
                context.metrics.CountIngest("floor_frames", 1);
                context.metrics.CountIngest("dirt_observations", static_cast<double>(cells.size()));
                json body = perception::FloorResultToJson(result, f.config.dirt, /*in_map=*/true);
                body["mission"] = mission;
                body["t"] = mapstore::FormatRfc3339(t);
                return JsonResponse(body);
              }});
}

}  // namespace cleanmap::api

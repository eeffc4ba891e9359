// The floor RGB-D pipeline over HTTP: a stateless route that answers for one frame in the camera
// frame, and the mission route that stores what a frame saw (dirt per map cell, floor objects,
// the robot pose) in one transaction. Frames are multipart/form-data: `color` (PNG, 8-bit),
// `depth` (PNG, 16-bit millimetres, registered to colour), optional `ignore` (PNG mask) and
// `metadata` (JSON).
#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "mapstore/time_format.h"
#include "perception/floor/floor_json.h"
#include "perception/floor/image_io.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

const FormPart& RequirePart(const ApiRequest& r, const std::string& name) {
  const auto it = r.parts.find(name);
  if (it == r.parts.end()) {
    throw InvalidInput("multipart field '" + name +
                       "' is missing: send color, depth (and metadata) as multipart/form-data");
  }
  return it->second;
}

struct FloorRequest {
  perception::FloorFrame frame;
  perception::FloorPipelineConfig config;
  json metadata = json::object();
};

FloorRequest ParseFloorRequest(const ApiRequest& r, const perception::FloorPipelineConfig& base) {
  if (r.Header("content-type").value_or("").rfind("multipart/form-data", 0) != 0) {
    throw ApiError(415, "Unsupported media type",
                   "send the frame as multipart/form-data with fields color, depth and metadata");
  }
  FloorRequest out;
  out.config = base;
  if (const auto it = r.parts.find("metadata"); it != r.parts.end()) {
    try {
      out.metadata = json::parse(it->second.content);
    } catch (const json::exception& e) {
      throw InvalidInput(std::string("metadata is not valid JSON: ") + e.what());
    }
    if (!out.metadata.is_object()) throw InvalidInput("metadata must be a JSON object");
    if (out.metadata.contains("intrinsics")) {
      const json& k = out.metadata["intrinsics"];
      out.config.intrinsics = {
          RequireNumber(k, "fx", "/intrinsics"), RequireNumber(k, "fy", "/intrinsics"),
          RequireNumber(k, "cx", "/intrinsics"), RequireNumber(k, "cy", "/intrinsics")};
    }
  }
  out.frame.color = perception::DecodeColor(RequirePart(r, "color").content, "color");
  out.frame.depth = perception::DecodeDepth(RequirePart(r, "depth").content, "depth");
  if (const auto it = r.parts.find("ignore"); it != r.parts.end()) {
    out.frame.ignore = perception::DecodeMask(it->second.content, "ignore");
    if (out.frame.ignore.width != out.frame.depth.width ||
        out.frame.ignore.height != out.frame.depth.height) {
      throw InvalidInput("the ignore mask must have the depth image's size");
    }
  }
  return out;
}

}  // namespace

void AddFloorRoutes(Router& router, ApiContext& context) {
  router.Add({"POST", "/api/v1/perception/floor", kRobots, context.config.max_frame_bytes,
              [&context](const ApiRequest& r) {
                const FloorRequest f = ParseFloorRequest(r, context.config.floor);
                const auto result = perception::ProcessFloorFrame(f.frame, f.config);
                return JsonResponse(
                    perception::FloorResultToJson(result, f.config.dirt, /*in_map=*/false));
              }});

  router.Add({"POST", "/api/v1/missions/{mission}/frames/floor", kRobots,
              context.config.max_frame_bytes, [&context](const ApiRequest& r) {
                const std::string& mission = r.path_params.at("mission");
                FloorRequest f = ParseFloorRequest(r, context.config.floor);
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

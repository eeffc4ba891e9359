// The forward RGB-D camera over HTTP: a stateless route that answers for one frame in the camera
// frame, and the mission route that stores the people a frame showed (upper bodies and leg pairs,
// as "upper_body" and "rgbd_legs" detections with the camera's map pose) and feeds the mission's
// tracker. The colour image is read in memory and dropped: neither route stores or answers it.
#include "api/json_body.h"
#include "api/rgbd_upload.h"
#include "api/routes.h"
#include "common/errors.h"
#include "common/time_format.h"
#include "perception/rgbd/rgbd_json.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

json DetectionsJson(const std::vector<maps::Detection>& detections) {
  json list = json::array();
  for (const maps::Detection& d : detections) {
    list.push_back({{"x", d.x}, {"y", d.y}, {"z", d.z}, {"probability", d.probability}});
  }
  return list;
}

geometry::Pose2D PoseOf(const json& metadata) {
  if (!metadata.contains("pose") || !metadata["pose"].is_object()) {
    throw InvalidInput("/metadata/pose must be an object {x, y, yaw}: the robot's pose");
  }
  const json& pose = metadata["pose"];
  return {RequireNumber(pose, "x", "/metadata/pose"), RequireNumber(pose, "y", "/metadata/pose"),
          RequireNumber(pose, "yaw", "/metadata/pose")};
}

}  // namespace

void AddRgbdRoutes(Router& router, ApiContext& context) {
  router.Add({"POST", "/api/v1/perception/rgbd", kRobots, context.config.max_frame_bytes,
              [&context](const ApiRequest& r) {
                const auto& pipeline = context.ingest.config();
                const RgbdUpload upload = ParseRgbdUpload(r, pipeline.rgbd_intrinsics);
                const auto people = perception::DetectRgbdPeople(
                    upload.frame, *context.ingest.UpperBodyTemplate(), pipeline.rgbd);
                return JsonResponse(perception::RgbdPeopleToJson(people));
              }});

  router.Add({"POST", "/api/v1/missions/{mission}/frames/rgbd", kRobots,
              context.config.max_frame_bytes, [&context](const ApiRequest& r) {
                const std::string& mission = r.path_params.at("mission");
                const RgbdUpload upload =
                    ParseRgbdUpload(r, context.ingest.config().rgbd_intrinsics);
                const double t = RequireInstant(upload.metadata, "t", "/metadata");
                const geometry::Pose2D pose = PoseOf(upload.metadata);
                const auto found = context.ingest.RgbdFrame(mission, t, pose, upload.frame);
                const auto& d = found.detections;  // committed
                context.metrics.CountIngest("rgbd_frames", 1);
                context.metrics.CountIngest(
                    "rgbd_detections", static_cast<double>(d.upper_bodies.size() + d.legs.size()));
                return JsonResponse({{"mission", mission},
                                     {"t", FormatRfc3339(t)},
                                     {"frame", "map"},
                                     {"upper_bodies", DetectionsJson(d.upper_bodies)},
                                     {"leg_pairs", DetectionsJson(d.legs)}});
              }});
}

}  // namespace cleanmap::api

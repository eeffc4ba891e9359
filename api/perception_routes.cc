#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "common/time_format.h"
#include "perception/lidar/cloud_io.h"
#include "perception/lidar/detection_json.h"

namespace cleanmap::api {
namespace {

perception::LidarCloud ReadCloudBody(const ApiRequest& r, perception::CloudReadStats* stats) {
  if (r.body.empty()) throw InvalidInput("the body is empty: send a point cloud");
  const std::string type = r.Header("content-type").value_or("");
  if (type.rfind("application/octet-stream", 0) == 0) {
    return perception::ParseBinCloud(r.body, "the body", stats);
  }
  if (type.rfind("application/x-pcd", 0) == 0) {
    try {
      return perception::ParsePcdCloud(r.body, "the body", stats);
    } catch (const InvalidInput& e) {
      throw InvalidInput(std::string("the body is not a readable PCD cloud: ") + e.what());
    }
  }
  throw ApiError(415, "Unsupported media type",
                 "send the cloud as application/octet-stream (float32 x, y, z, intensity "
                 "records, little-endian) or application/x-pcd");
}

double RequireQueryNumber(const ApiRequest& r, const std::string& name) {
  const auto text = r.Query(name);
  if (!text) throw InvalidInput("?" + name + "= is required");
  try {
    size_t used = 0;
    const double v = std::stod(*text, &used);
    if (used == text->size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InvalidInput("?" + name + "= must be a finite number, got '" + *text + "'");
}

}  // namespace

void AddPerceptionRoutes(Router& router, ApiContext& context) {
  // A frame of the mission: people found in it go to the mission in the map frame, and the
  // robot pose of the frame to its poses.
  router.Add(
      {"POST", "/api/v1/missions/{mission}/frames/lidar", kRobots, context.config.max_frame_bytes,
       [&context](const ApiRequest& r) {
         const std::string& mission = r.path_params.at("mission");
         const auto t_text = r.Query("t");
         if (!t_text) throw InvalidInput("?t= (the frame's time, RFC 3339) is required");
         const auto t = ParseInstant(*t_text);
         if (!t) throw InvalidInput("?t= must be an RFC 3339 time, got '" + *t_text + "'");
         const geometry::Pose2D pose{RequireQueryNumber(r, "x"), RequireQueryNumber(r, "y"),
                                     RequireQueryNumber(r, "yaw")};
         perception::CloudReadStats stats;
         perception::LidarCloud cloud = ReadCloudBody(r, &stats);
         const size_t points = cloud.size();
         const auto frame = context.ingest.LidarFrame(mission, *t, pose, std::move(cloud));
         nlohmann::json list = nlohmann::json::array();
         for (const auto& p : frame.people) {
           list.push_back({{"x", p.x}, {"y", p.y}, {"z", p.z}, {"probability", p.probability}});
         }
         context.metrics.CountIngest("lidar_frames", 1);
         context.metrics.CountIngest("lidar_detections", static_cast<double>(frame.people.size()));
         return JsonResponse({{"mission", mission},
                              {"t", FormatRfc3339(*t)},
                              {"frame", "map"},
                              {"points", points},
                              {"detections", list}});
       }});

  router.Add({"POST", "/api/v1/perception/lidar", kRobots, context.config.max_frame_bytes,
              [&context](const ApiRequest& r) {
                perception::CloudReadStats stats;
                const perception::LidarCloud cloud = ReadCloudBody(r, &stats);
                const bool candidates = r.Query("candidates").value_or("") == "true";
                const auto detector = context.ingest.LidarDetector();
                const auto found = detector->Candidates(cloud);
                nlohmann::json j = {
                    {"frame", "sensor"},
                    {"points", cloud.size()},
                    {"dropped_points", stats.dropped_non_finite + stats.dropped_zero},
                    {"threshold", detector->config().threshold},
                    {"layout", perception::ToString(detector->config().layout)}};
                j[candidates ? "candidates" : "detections"] =
                    perception::DetectionsToJson(found, candidates, candidates);
                return JsonResponse(j);
              }});
}

}  // namespace cleanmap::api

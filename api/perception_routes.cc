#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "mapstore/time_format.h"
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
         const auto t = mapstore::ParseInstant(*t_text);
         if (!t) throw InvalidInput("?t= must be an RFC 3339 time, got '" + *t_text + "'");
         const perception::Pose2D pose{RequireQueryNumber(r, "x"), RequireQueryNumber(r, "y"),
                                       RequireQueryNumber(r, "yaw")};
         if (!context.store.FindMission(mission)) {
           throw NotFound("no mission '" + mission + "'");
         }
         perception::CloudReadStats stats;
         const perception::LidarCloud cloud = ReadCloudBody(r, &stats);
         const auto candidates = context.LidarDetector()->Candidates(cloud);
         const Eigen::Isometry3d map_from_sensor =
             perception::MapFromSensor(pose, context.config.lidar_extrinsics);
         std::vector<mapstore::Detection> detections;
         std::vector<pipeline::LearningCandidate> learning;
         nlohmann::json list = nlohmann::json::array();
         for (const auto& c : candidates) {
           const Eigen::Vector3d p = map_from_sensor * c.centroid.cast<double>();
           learning.push_back({c.features, p.x(), p.y()});
           if (!c.is_person) continue;
           detections.push_back({*t, p.x(), p.y(), p.z(), c.probability});
           list.push_back(
               {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}, {"probability", c.probability}});
         }
         const mapstore::Pose robot{*t, pose.x, pose.y, pose.yaw};
         context.store.AddSensorFrame(mission, "lidar", robot, detections);  // committed here
         const std::string site = context.store.FindMission(mission)->site_id;
         if (context.static_maps.WantsFrame(site)) {
           std::vector<Eigen::Vector3f> points;
           const Eigen::Isometry3f to_map = map_from_sensor.cast<float>();
           for (size_t k = 0; k < cloud.size(); k += 4) {
             points.push_back(to_map * Eigen::Vector3f(cloud[k].x, cloud[k].y, cloud[k].z));
           }
           context.static_maps.AddScan(site, points, map_from_sensor.translation());
         }
         context.tracking.OnDetections(mission, "lidar", detections);
         context.learner.AddFrame(mission, *t, learning);
         context.metrics.CountIngest("lidar_frames", 1);
         context.metrics.CountIngest("lidar_detections", static_cast<double>(detections.size()));
         return JsonResponse({{"mission", mission},
                              {"t", mapstore::FormatRfc3339(*t)},
                              {"frame", "map"},
                              {"points", cloud.size()},
                              {"detections", list}});
       }});

  router.Add({"POST", "/api/v1/perception/lidar", kRobots, context.config.max_frame_bytes,
              [&context](const ApiRequest& r) {
                perception::CloudReadStats stats;
                const perception::LidarCloud cloud = ReadCloudBody(r, &stats);
                const bool candidates = r.Query("candidates").value_or("") == "true";
                const auto detector = context.LidarDetector();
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

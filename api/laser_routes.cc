// 2D laser scans: people from leg pairs, for a mission (into its detections and live tracks) or
// stateless.
#include <limits>

#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "common/time_format.h"
#include "geometry/frames.h"

namespace cleanmap::api {
namespace {

constexpr size_t kMaxBeams = 100000;

// {"angle_min", "angle_increment", "range_min", "range_max", "ranges": [metres | null, ...]}
// with null for beams without a return (JSON has no inf).
perception::LaserScan ParseScan(const nlohmann::json& body) {
  if (!body.is_object()) throw InvalidInput("the body must be a JSON object");
  perception::LaserScan scan;
  scan.angle_min = RequireNumber(body, "angle_min", "");
  scan.angle_increment = RequireNumber(body, "angle_increment", "");
  scan.range_min = RequireNumber(body, "range_min", "");
  scan.range_max = RequireNumber(body, "range_max", "");
  if (!(scan.angle_increment > 0)) throw InvalidInput("/angle_increment must be positive");
  if (scan.range_min < 0 || !(scan.range_max > scan.range_min)) {
    throw InvalidInput("/range_max must be above /range_min >= 0");
  }
  if (!body.contains("ranges") || !body["ranges"].is_array()) {
    throw InvalidInput("/ranges must be an array of metres (null: no return)");
  }
  const auto& ranges = body["ranges"];
  if (ranges.size() > kMaxBeams) {
    throw InvalidInput("/ranges has more than " + std::to_string(kMaxBeams) + " beams");
  }
  scan.ranges.reserve(ranges.size());
  for (size_t k = 0; k < ranges.size(); ++k) {
    if (ranges[k].is_null()) {
      scan.ranges.push_back(std::numeric_limits<float>::infinity());
    } else if (ranges[k].is_number()) {
      scan.ranges.push_back(ranges[k].get<float>());
    } else {
      throw InvalidInput("/ranges/" + std::to_string(k) + " must be a number or null");
    }
  }
  return scan;
}

nlohmann::json PeopleToJson(const std::vector<perception::LegPerson>& people,
                            const Eigen::Isometry3d& to_frame) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : people) {
    const Eigen::Vector3d q = to_frame * Eigen::Vector3d(p.position.x(), p.position.y(), 0.0);
    list.push_back({{"x", q.x()}, {"y", q.y()}, {"legs", p.legs}, {"probability", p.probability}});
  }
  return list;
}

}  // namespace

void AddLaserRoutes(Router& router, ApiContext& context) {
  // A scan of the mission taken at robot pose {"pose": {"x", "y", "yaw"}}, "t": the scan's time.
  router.Add({"POST", "/api/v1/missions/{mission}/frames/scan2d", kRobots,
              context.config.max_body_bytes, [&context](const ApiRequest& r) {
                const std::string& mission = r.path_params.at("mission");
                const nlohmann::json body = ParseJsonBody(r);
                const double t = RequireInstant(body, "t", "");
                if (!body.contains("pose") || !body["pose"].is_object()) {
                  throw InvalidInput("/pose must be an object {x, y, yaw}: the robot's pose");
                }
                const geometry::Pose2D pose{RequireNumber(body["pose"], "x", "/pose"),
                                            RequireNumber(body["pose"], "y", "/pose"),
                                            RequireNumber(body["pose"], "yaw", "/pose")};
                perception::LaserScan scan = ParseScan(body);
                scan.t = t;
                const pipeline::PerceivedScan found =
                    context.ingest.LaserScanFrame(mission, t, pose, scan);
                context.metrics.CountIngest("laser_scans", 1);
                context.metrics.CountIngest("leg_detections",
                                            static_cast<double>(found.detections.size()));
                return JsonResponse({{"mission", mission},
                                     {"t", FormatRfc3339(t)},
                                     {"frame", "map"},
                                     {"beams", scan.ranges.size()},
                                     {"people", PeopleToJson(found.people, found.map_from_laser)}});
              }});

  // Stateless: people in the laser frame.
  router.Add({"POST", "/api/v1/perception/scan2d", kRobots, context.config.max_body_bytes,
              [&context](const ApiRequest& r) {
                const perception::LaserScan scan = ParseScan(ParseJsonBody(r));
                const auto people = context.ingest.LegDetector()->DetectPeople(scan);
                return JsonResponse(
                    {{"frame", "laser"},
                     {"beams", scan.ranges.size()},
                     {"people", PeopleToJson(people, Eigen::Isometry3d::Identity())}});
              }});
}

}  // namespace cleanmap::api

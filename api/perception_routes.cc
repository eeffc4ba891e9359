#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "api/json_body.h"
#include "api/routes.h"
#include "common/errors.h"
#include "perception/lidar/cloud_io.h"
#include "perception/lidar/detection_json.h"

namespace cleanmap::api {
namespace {

// PCL reads PCD only from files: the body goes through a private temporary file.
perception::LidarCloud ReadPcdBody(const std::string& body, perception::CloudReadStats* stats) {
  char path[] = "/tmp/cleanmap-cloud-XXXXXX";
  const int fd = ::mkstemp(path);
  if (fd < 0) throw std::runtime_error("cannot create a temporary file");
  ::close(fd);
  struct Remove {
    const char* p;
    ~Remove() { ::unlink(p); }
  } remove{path};
  std::ofstream(path, std::ios::binary)
      .write(body.data(), static_cast<std::streamsize>(body.size()));
  const std::string renamed = std::string(path) + ".pcd";
  if (std::rename(path, renamed.c_str()) != 0)
    throw std::runtime_error("cannot rename a temporary file");
  struct RemoveRenamed {
    std::string p;
    ~RemoveRenamed() { ::unlink(p.c_str()); }
  } remove_renamed{renamed};
  try {
    return perception::ReadPcdFile(renamed, stats);
  } catch (const InvalidInput&) {
    throw InvalidInput("the body is not a readable PCD cloud");
  }
}

}  // namespace

void AddPerceptionRoutes(Router& router, ApiContext& context) {
  router.Add({"POST", "/api/v1/perception/lidar", kRobots, context.config.max_frame_bytes,
              [&context](const ApiRequest& r) {
                const std::string type = r.Header("content-type").value_or("");
                perception::CloudReadStats stats;
                perception::LidarCloud cloud;
                if (type.rfind("application/octet-stream", 0) == 0) {
                  cloud = perception::ParseBinCloud(r.body, "the body", &stats);
                } else if (type.rfind("application/x-pcd", 0) == 0) {
                  cloud = ReadPcdBody(r.body, &stats);
                } else {
                  throw ApiError(415, "Unsupported media type",
                                 "send the cloud as application/octet-stream (float32 x, y, z, "
                                 "intensity records, little-endian) or application/x-pcd");
                }
                const bool candidates = r.Query("candidates").value_or("") == "true";
                const auto detector = context.lidar.Get();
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

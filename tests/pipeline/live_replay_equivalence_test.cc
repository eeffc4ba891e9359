// One simulated mission, sent to the server's routes frame by frame as a robot would and
// replayed from its mission log: both go through pipeline::FrameIngest, so both stores must hold
// the same poses, detections, trajectories, dirt, floor objects, layers, static map and (the site
// keeping them) floor images, and the online learner must have seen the same clusters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "api/auth.h"
#include "api/routes.h"
#include "geometry/pose.h"
#include "mapstore/map_store.h"
#include "missionlog/mission_log.h"
#include "pipeline/replay.h"
#include "sim/mission_simulator.h"
#include "tests/testing/api_request.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap {
namespace {

using nlohmann::json;

std::string Number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string FileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The recorded robot: its mounts and camera, the server's settings otherwise.
pipeline::PipelineConfig ConfigFor(const missionlog::MissionLogInfo& info) {
  pipeline::PipelineConfig config;
  config.lidar_mount = info.lidar_mount;
  config.laser_mount = info.laser_mount.value();
  config.floor.extrinsics = info.floor_mount;
  config.floor.intrinsics = info.floor_intrinsics;
  config.learning.enabled = true;
  // No round trains within the mission: training runs beside ingest, so a model activated in
  // the middle would make the detections depend on timing.
  config.learning.positives_per_round = 100000;
  return config;
}

// A robot on the routes: the router of a real ApiContext, without sockets.
class RobotClient {
 public:
  RobotClient(mapstore::MapStore& store, const pipeline::PipelineConfig& config)
      : context_(store, api::ApiConfig{}, config), router_(api::BuildRouter(context_)) {
    robot_ = api::IssueToken(store, "robot", api::Role::kRobot);
    operator_ = api::IssueToken(store, "operator", api::Role::kOperator);
  }

  json Send(const std::string& method, const std::string& target, const std::string& body,
            const std::string& type = "application/json", bool as_operator = false) {
    const api::ApiRequest r =
        testing::MakeRequest(method, target, as_operator ? operator_ : robot_, body, type);
    const api::ApiResponse response = router_->Dispatch(r);
    EXPECT_LT(response.status, 300) << method << " " << r.path << ": " << response.body;
    return response.body.empty() ? json() : json::parse(response.body);
  }

  pipeline::FrameIngest& ingest() { return context_.ingest; }

 private:
  api::ApiContext context_;
  std::unique_ptr<api::Router> router_;
  std::string robot_, operator_;
};

std::string FloorUpload(const missionlog::MissionLog& log, const missionlog::FloorFrameRef& f,
                        const geometry::Pose2D& pose, const std::string& boundary) {
  const auto& k = log.info.floor_intrinsics;
  const json metadata = {{"t", f.t},
                         {"pose", {{"x", pose.x}, {"y", pose.y}, {"yaw", pose.yaw}}},
                         {"intrinsics", {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}}}};
  std::string body;
  auto part = [&](const std::string& name, const std::string& type, const std::string& bytes) {
    body += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"" + name +
            "\"; filename=\"" + name + "\"\r\nContent-Type: " + type + "\r\n\r\n" + bytes + "\r\n";
  };
  part("color", "image/png", FileBytes(log.dir / "floor" / f.color));
  part("depth", "image/png", FileBytes(log.dir / "floor" / f.depth));
  part("metadata", "application/json", metadata.dump());
  return body + "--" + boundary + "--\r\n";
}

json ScanBody(const perception::LaserScan& scan, const geometry::Pose2D& pose) {
  json ranges = json::array();
  for (const float r : scan.ranges) ranges.push_back(std::isfinite(r) ? json(r) : json(nullptr));
  return {{"t", scan.t},
          {"pose", {{"x", pose.x}, {"y", pose.y}, {"yaw", pose.yaw}}},
          {"angle_min", scan.angle_min},
          {"angle_increment", scan.angle_increment},
          {"range_min", scan.range_min},
          {"range_max", scan.range_max},
          {"ranges", ranges}};
}

// The site keeps its floor images (for as long as it may), so both keep the same images too.
constexpr int kFloorImageDays = 3650;

// Every frame of the log in time order over the routes, as replay orders them.
void SendMission(const missionlog::MissionLog& log, RobotClient& robot) {
  const auto& info = log.info;
  const json site = {{"id", info.site.id},
                     {"name", info.site.name},
                     {"timezone", info.site.timezone},
                     {"cell_size", info.site.cell_size},
                     {"slot_minutes", info.site.slot_minutes},
                     {"floor_image_days", kFloorImageDays}};
  robot.Send("POST", "/api/v1/sites", site.dump(), "application/json", /*as_operator=*/true);
  robot.Send("POST", "/api/v1/sites/" + info.site.id + "/missions",
             json{{"id", info.mission_id}, {"robot", info.robot}, {"start", info.start_t}}.dump());
  const std::string mission = "/api/v1/missions/" + info.mission_id;
  json poses = json::array();
  for (const auto& p : log.poses) {
    poses.push_back({{"t", p.t}, {"x", p.x}, {"y", p.y}, {"yaw", p.yaw}});
  }
  robot.Send("POST", mission + "/poses", poses.dump());
  std::vector<std::pair<double, int>> order;  // (t, 0 lidar | 1 floor | 2 scan), stable like replay
  for (const auto& f : log.lidar) order.push_back({f.t, 0});
  for (const auto& f : log.floor) order.push_back({f.t, 1});
  for (const auto& f : log.scans) order.push_back({f.t, 2});
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  size_t lidar = 0, floor = 0, scan = 0;
  missionlog::Scan2dReader scans(log);
  for (const auto& [t, kind] : order) {
    const geometry::Pose2D pose = geometry::PoseAt(log.poses, t);
    if (kind == 0) {
      const auto& f = log.lidar[lidar++];
      robot.Send("POST",
                 mission + "/frames/lidar?t=" + Number(f.t) + "&x=" + Number(pose.x) +
                     "&y=" + Number(pose.y) + "&yaw=" + Number(pose.yaw),
                 FileBytes(log.dir / "lidar" / f.file), "application/octet-stream");
    } else if (kind == 1) {
      robot.Send("POST", mission + "/frames/floor",
                 FloorUpload(log, log.floor[floor++], pose, "frame-boundary-42"),
                 "multipart/form-data; boundary=frame-boundary-42");
    } else {
      perception::LaserScan s = scans.Read(log.scans[scan++]);
      s.t = t;
      robot.Send("POST", mission + "/frames/scan2d", ScanBody(s, pose).dump());
    }
  }
  robot.Send("POST", mission + "/end", json{{"end", info.end_t}}.dump());
}

void ExpectSameLayer(const maps::TiledLayer& a, const maps::TiledLayer& b,
                     const std::string& what) {
  geometry::CellIndex a_min, a_max, b_min, b_max;
  ASSERT_EQ(a.TileBounds(&a_min, &a_max), b.TileBounds(&b_min, &b_max)) << what;
  if (a.empty()) return;
  ASSERT_EQ(a_min, b_min) << what;
  ASSERT_EQ(a_max, b_max) << what;
  int differ = 0;
  for (int32_t j = a_min.j; j <= a_max.j; ++j) {
    for (int32_t i = a_min.i; i <= a_max.i; ++i) {
      const double x = a.Get({i, j}), y = b.Get({i, j});
      differ += !(x == y || (std::isnan(x) && std::isnan(y)));
    }
  }
  EXPECT_EQ(differ, 0) << what;
}

// Every floor frame's PNGs, as the log holds them, at the frame's time and pose, in both stores.
void ExpectSameFloorImages(const missionlog::MissionLog& log, mapstore::MapStore& replayed,
                           mapstore::MapStore& live) {
  const auto a = replayed.ListFloorImages(log.info.site.id);
  const auto b = live.ListFloorImages(log.info.site.id);
  ASSERT_EQ(a.size(), log.floor.size());
  ASSERT_EQ(b.size(), log.floor.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].pose.t, log.floor[k].t);
    EXPECT_EQ(b[k].pose.t, log.floor[k].t);
    EXPECT_EQ(a[k].pose.x, b[k].pose.x);
    EXPECT_EQ(a[k].pose.yaw, b[k].pose.yaw);
    const std::string color = FileBytes(log.dir / "floor" / log.floor[k].color);
    const std::string depth = FileBytes(log.dir / "floor" / log.floor[k].depth);
    const auto part = mapstore::FloorImagePart::kColor;
    EXPECT_EQ(replayed.ReadFloorImage(log.info.site.id, a[k].id, part), color);
    EXPECT_EQ(live.ReadFloorImage(log.info.site.id, b[k].id, part), color);
    EXPECT_EQ(live.ReadFloorImage(log.info.site.id, b[k].id, mapstore::FloorImagePart::kDepth),
              depth);
  }
}

TEST(LiveReplayEquivalenceTest, ASimulatedMissionGivesTheSameStoreOverHttpAndReplayed) {
  testing::TempDir dir("live_replay");
  sim::SimulationConfig sim;
  sim.mission_hours = {12.0};
  sim.mission_minutes = 1.0;
  sim.lidar_hz = 4;
  sim.azimuth_step_deg = 0.4;
  sim.floor_width = 320;
  sim.seed = 23;
  std::ostringstream progress;
  const auto summary = sim::Simulate(sim, dir.File("logs"), progress);
  ASSERT_EQ(summary.missions.size(), 1u);
  const missionlog::MissionLog log = missionlog::ReadMissionLog(summary.missions[0]);
  ASSERT_FALSE(log.lidar.empty());
  ASSERT_FALSE(log.floor.empty());
  ASSERT_FALSE(log.scans.empty());
  const pipeline::PipelineConfig config = ConfigFor(log.info);

  mapstore::MapStoreConfig replayed_config, live_config;
  replayed_config.path = dir.File("replayed.db");
  live_config.path = dir.File("live.db");
  replayed_config.synchronous_full = live_config.synchronous_full = false;
  mapstore::MapStore replayed(replayed_config), live(live_config);

  maps::Site site = log.info.site;
  site.floor_image_days = kFloorImageDays;
  replayed.CreateSite(site);
  pipeline::MissionReplayer replayer(replayed, config);
  std::ostringstream replay_progress;
  const auto stats = replayer.Replay(log, {}, replay_progress, false);
  RobotClient robot(live, config);
  SendMission(log, robot);

  const std::string& id = log.info.mission_id;
  EXPECT_GT(stats.detections, 0);
  EXPECT_GT(stats.tracks, 0);
  const auto a = replayed.GetMissionSummary(id), b = live.GetMissionSummary(id);
  EXPECT_EQ(a.pose_count, b.pose_count);
  EXPECT_EQ(a.detection_count, b.detection_count);
  EXPECT_EQ(a.track_count, b.track_count);
  EXPECT_EQ(a.track_point_count, b.track_point_count);
  EXPECT_EQ(a.dirt_observation_count, b.dirt_observation_count);
  EXPECT_EQ(a.floor_object_count, b.floor_object_count);
  EXPECT_EQ(a.mission.start_t, b.mission.start_t);
  EXPECT_EQ(a.mission.end_t, b.mission.end_t);
  EXPECT_TRUE(a.mission.ended && b.mission.ended);
  for (const std::string detector : {"lidar", "legs"}) {
    const auto x = replayed.ReadDetections(id, detector), y = live.ReadDetections(id, detector);
    ASSERT_EQ(x.size(), y.size()) << detector;
    EXPECT_GT(x.size(), 0u) << detector;
    for (size_t k = 0; k < x.size(); ++k) {
      EXPECT_EQ(x[k].t, y[k].t);
      EXPECT_EQ(x[k].x, y[k].x);
      EXPECT_EQ(x[k].y, y[k].y);
      EXPECT_EQ(x[k].probability, y[k].probability);
    }
  }
  const auto tracks_a = replayed.ReadMissionTracks(id), tracks_b = live.ReadMissionTracks(id);
  ASSERT_EQ(tracks_a.size(), tracks_b.size());
  for (size_t k = 0; k < tracks_a.size(); ++k) {
    EXPECT_EQ(tracks_a[k].id, tracks_b[k].id);
    EXPECT_EQ(tracks_a[k].points.size(), tracks_b[k].points.size());
  }
  for (const auto layer : {maps::LayerName::kPasses, maps::LayerName::kPersonSeconds,
                           maps::LayerName::kObservedSeconds, maps::LayerName::kDirt,
                           maps::LayerName::kDirtObserved, maps::LayerName::kDirtScore}) {
    ExpectSameLayer(
        replayed.QueryLayer(log.info.site.id, layer, mapstore::LayerSelector::Mission(id)),
        live.QueryLayer(log.info.site.id, layer, mapstore::LayerSelector::Mission(id)),
        std::string(ToString(layer)));
  }
  const auto map_a = replayed.GetStaticMap(log.info.site.id);
  const auto map_b = live.GetStaticMap(log.info.site.id);
  ASSERT_TRUE(map_a && map_b);
  EXPECT_EQ(map_a->cells, map_b->cells);
  EXPECT_EQ(map_a->i0, map_b->i0);
  EXPECT_EQ(map_a->j0, map_b->j0);
  // Online learning saw the same clusters and labelled the same samples.
  const auto learned_a = replayer.ingest().learner().Status();
  const auto learned_b = robot.ingest().learner().Status();
  EXPECT_GT(learned_a.round_positives + learned_a.round_negatives, 0);
  EXPECT_EQ(learned_a.round_positives, learned_b.round_positives);
  EXPECT_EQ(learned_a.round_negatives, learned_b.round_negatives);
  EXPECT_EQ(replayed.ListModels(pipeline::kLidarModelKind).size(),
            live.ListModels(pipeline::kLidarModelKind).size());
  ExpectSameFloorImages(log, replayed, live);
}

}  // namespace
}  // namespace cleanmap

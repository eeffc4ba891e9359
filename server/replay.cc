#include "server/replay.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "mapstore/time_format.h"
#include "perception/floor/image_io.h"
#include "perception/lidar/cloud_io.h"
#include "pipeline/leg_detections.h"
#include "server/command_line.h"
#include "server/server_config.h"

namespace cleanmap::server {
namespace {

// Frames, rate and time left; on a terminal one line redrawn, otherwise a line per 10 %.
class Progress {
 public:
  Progress(std::ostream& out, bool bar, std::string name, size_t total)
      : out_(out), bar_(bar), name_(std::move(name)), total_(std::max<size_t>(1, total)) {}

  void Update(size_t frames_done) {
    const double done = static_cast<double>(frames_done), total = static_cast<double>(total_);
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? done / elapsed : 0.0;
    const double eta = rate > 0 ? (total - done) / rate : 0.0;
    if (bar_) {
      if (frames_done != total_ && now - last_ < std::chrono::milliseconds(200)) return;
      last_ = now;
      const int filled = static_cast<int>(30.0 * done / total);
      out_ << "\r" << name_ << " [" << std::string(filled, '#') << std::string(30 - filled, '.')
           << "] " << frames_done << "/" << total_ << " frames " << static_cast<int>(rate)
           << "/s ETA " << static_cast<int>(eta) << " s   " << (frames_done == total_ ? "\n" : "")
           << std::flush;
      return;
    }
    const int decile = static_cast<int>(10.0 * done / total);
    if (decile == last_decile_ && frames_done != total_) return;
    last_decile_ = decile;
    out_ << name_ << ": " << frames_done << "/" << total_ << " frames, " << static_cast<int>(rate)
         << " frames/s, ETA " << static_cast<int>(eta) << " s\n";
  }

 private:
  std::ostream& out_;
  bool bar_;
  std::string name_;
  size_t total_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
  int last_decile_ = -1;
};

perception::Pose2D PoseAt(const std::vector<mapstore::Pose>& poses, double t) {
  const auto it = std::lower_bound(poses.begin(), poses.end(), t,
                                   [](const mapstore::Pose& p, double v) { return p.t < v; });
  if (it == poses.begin()) return {it->x, it->y, it->yaw};
  if (it == poses.end()) return {poses.back().x, poses.back().y, poses.back().yaw};
  const auto& a = *(it - 1);
  const auto& b = *it;
  return perception::InterpolatePose({a.x, a.y, a.yaw}, a.t, {b.x, b.y, b.yaw}, b.t, t);
}

}  // namespace

ReplayStats ReplayMission(const MissionLog& log, mapstore::MapStore& store,
                          const ReplayConfig& config, std::ostream& progress_out,
                          bool progress_bar) {
  const auto started = std::chrono::steady_clock::now();
  ReplayStats stats;
  const MissionLogInfo& info = log.info;
  stats.mission = info.mission_id;
  if (!store.FindSite(info.site.id)) store.CreateSite(info.site);
  const mapstore::Site site = store.GetSite(info.site.id);
  const double until = config.until.value_or(info.end_t);
  const int max_frames = config.max_frames.value_or(1 << 30);

  std::vector<mapstore::Pose> poses;
  for (const auto& p : log.poses) {
    if (p.t <= until) poses.push_back(p);
  }
  std::sort(poses.begin(), poses.end(),
            [](const mapstore::Pose& a, const mapstore::Pose& b) { return a.t < b.t; });
  if (poses.empty()) throw InvalidInput(log.dir.string() + ": no robot poses before --until");

  // Frames of all sensors, in time order.
  struct Frame {
    double t;
    const LidarFrameRef* lidar;
    const FloorFrameRef* floor;
    const Scan2dRef* scan = nullptr;
  };
  std::vector<Frame> frames;
  for (const auto& f : log.lidar) {
    if (f.t <= until) frames.push_back({f.t, &f, nullptr});
  }
  for (const auto& f : log.floor) {
    if (f.t <= until) frames.push_back({f.t, nullptr, &f});
  }
  for (const auto& f : log.scans) {
    if (f.t <= until) frames.push_back({f.t, nullptr, nullptr, &f});
  }
  std::stable_sort(frames.begin(), frames.end(),
                   [](const Frame& a, const Frame& b) { return a.t < b.t; });
  if (static_cast<int>(frames.size()) > max_frames) frames.resize(static_cast<size_t>(max_frames));

  std::optional<perception::HumanDetector> detector;
  if (!log.lidar.empty()) detector.emplace(config.lidar);
  std::optional<perception::LegDetector> leg_detector;
  std::optional<Scan2dReader> scan_reader;
  if (!log.scans.empty()) {
    leg_detector.emplace(config.legs);
    scan_reader.emplace(log);
  }
  perception::FloorPipelineConfig floor = config.floor;
  floor.intrinsics = info.floor_intrinsics;
  floor.extrinsics = info.floor_mount;
  floor.cell_size_m = site.cell_size;

  // The static map grows with every replayed mission.
  mapstore::OccupancyBuilder occupancy(config.static_map);
  if (const auto stored = store.GetStaticMap(site.id)) occupancy.Load(stored->octree);
  int lidar_seen = 0;
  // Ray casting into the OctoMap runs beside the detector, one scan at a time.
  std::future<void> scan_in_flight;

  mapstore::MissionData data;
  data.mission = {info.mission_id, site.id, info.robot, info.start_t, std::nullopt, true};
  data.poses = poses;
  auto& detections = data.detections["lidar"];
  std::vector<mapstore::Detection> leg_detections;
  Progress progress(progress_out, progress_bar, info.mission_id, frames.size());
  size_t done = 0;
  for (const Frame& frame : frames) {
    const perception::Pose2D pose = PoseAt(poses, frame.t);
    try {
      if (frame.lidar) {
        const auto path = (log.dir / "lidar" / frame.lidar->file).string();
        const auto cloud = perception::ReadCloudFile(path);
        const Eigen::Isometry3d map_from_sensor = perception::MapFromSensor(pose, info.lidar_mount);
        for (const auto& person : detector->Detect(cloud)) {
          const Eigen::Vector3d p = map_from_sensor * person.centroid.cast<double>();
          detections.push_back({frame.t, p.x(), p.y(), p.z(), person.probability});
        }
        if (config.static_map_every > 0 && lidar_seen++ % config.static_map_every == 0) {
          std::vector<Eigen::Vector3f> points;
          points.reserve(cloud.size() / 4 + 1);
          const Eigen::Isometry3f to_map = map_from_sensor.cast<float>();
          for (size_t k = 0; k < cloud.size(); k += 4) {
            points.push_back(to_map * Eigen::Vector3f(cloud[k].x, cloud[k].y, cloud[k].z));
          }
          if (scan_in_flight.valid()) scan_in_flight.get();
          scan_in_flight = std::async(std::launch::async,
                                      [&occupancy, scan = std::move(points),
                                       origin = Eigen::Vector3d(map_from_sensor.translation())] {
                                        occupancy.AddScan(scan, origin);
                                      });
        }
        ++stats.lidar_frames;
      } else if (frame.scan) {
        const perception::LaserScan scan = scan_reader->Read(*frame.scan);
        const auto found = pipeline::LegDetectionsInMap(
            leg_detector->DetectPeople(scan), perception::MapFromSensor(pose, *info.laser_mount),
            frame.t);
        leg_detections.insert(leg_detections.end(), found.begin(), found.end());
        ++stats.laser_scans;
      } else {
        perception::FloorFrame f;
        const auto color = (log.dir / "floor" / frame.floor->color).string();
        const auto depth = (log.dir / "floor" / frame.floor->depth).string();
        f.color = perception::DecodeColor(perception::ReadFileBytes(color), color);
        f.depth = perception::DecodeDepth(perception::ReadFileBytes(depth), depth);
        f.pose = pose;
        const auto r = perception::ProcessFloorFrame(f, floor);
        for (const auto& c : r.cells) data.dirt.push_back({frame.t, c.x, c.y, c.score, c.dirty});
        for (const auto& o : r.objects) {
          data.floor_objects.push_back({frame.t, o.x, o.y, o.width_m, o.length_m, o.height_m});
        }
        ++stats.floor_frames;
      }
    } catch (const InvalidInput& e) {
      // A corrupt frame is reported and skipped; the mission goes on.
      ++stats.skipped_frames;
      stats.problems.push_back(mapstore::FormatRfc3339(frame.t) + ": " + e.what());
      progress_out << (progress_bar ? "\n" : "") << info.mission_id
                   << ": skipped a frame: " << e.what() << "\n";
    }
    progress.Update(++done);
  }
  if (scan_in_flight.valid()) scan_in_flight.get();
  stats.leg_detections = static_cast<int>(leg_detections.size());
  if (!leg_detections.empty()) data.detections["legs"] = std::move(leg_detections);
  data.tracks = pipeline::TrackDetections(config.tracking, data.detections);
  data.mission.end_t = std::min(until, info.end_t);
  // One transaction: all of the mission and the static map it extended, or nothing.
  std::optional<mapstore::StaticMap> static_map;
  if (occupancy.scans() > 0) static_map = occupancy.Project(site.cell_size);
  store.ImportMission(data, static_map ? &*static_map : nullptr);
  stats.detections = static_cast<int>(detections.size());
  stats.tracks = static_cast<int>(data.tracks.size());
  stats.dirt_observations = static_cast<int>(data.dirt.size());
  stats.floor_objects = static_cast<int>(data.floor_objects.size());
  stats.mission_seconds = *data.mission.end_t - info.start_t;
  stats.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return stats;
}

int ReplayCommand(const std::vector<std::string>& args, std::ostream& out) {
  const CommandLine cl(args, {"--db", "--config", "--until", "--frames"});
  if (cl.positional().empty()) throw InvalidInput("give one or more mission log folders");
  ServerConfig server;
  if (const auto path = cl.Optional("--config")) ApplyConfigFile(*path, &server);
  ValidateConfig(server);
  ReplayConfig config;
  config.lidar = server.api.lidar;
  config.tracking = server.api.tracking;
  config.floor = server.api.floor;
  config.legs = server.api.legs;
  config.static_map = server.api.static_map;
  config.static_map_every = server.api.static_map_every;
  if (const auto until = cl.Optional("--until")) {
    const auto t = mapstore::ParseInstant(*until);
    if (!t) throw InvalidInput("--until must be an RFC 3339 time or Unix seconds");
    config.until = *t;
  }
  if (cl.Optional("--frames")) {
    config.max_frames = cl.Integer("--frames", 0);
    if (*config.max_frames < 0) throw InvalidInput("--frames must be >= 0");
  }
  mapstore::MapStoreConfig store_config = server.store;
  store_config.path = cl.Required("--db");
  mapstore::MapStore store(store_config);
  const bool bar = ::isatty(STDERR_FILENO) == 1;
  nlohmann::json missions = nlohmann::json::array();
  for (const std::string& dir : cl.positional()) {
    const MissionLog log = ReadMissionLog(dir);
    const ReplayStats s = ReplayMission(log, store, config, std::cerr, bar);
    missions.push_back(
        {{"mission", s.mission},
         {"lidar_frames", s.lidar_frames},
         {"floor_frames", s.floor_frames},
         {"laser_scans", s.laser_scans},
         {"skipped_frames", s.skipped_frames},
         {"detections", s.detections},
         {"leg_detections", s.leg_detections},
         {"tracks", s.tracks},
         {"dirt_observations", s.dirt_observations},
         {"floor_objects", s.floor_objects},
         {"mission_seconds", s.mission_seconds},
         {"wall_seconds", s.wall_seconds},
         {"real_time_factor", s.wall_seconds > 0 ? s.mission_seconds / s.wall_seconds : 0.0}});
  }
  out << nlohmann::json{{"missions", missions}}.dump() << "\n";
  return 0;
}

}  // namespace cleanmap::server

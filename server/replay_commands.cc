#include "server/replay_commands.h"

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/time_format.h"
#include "missionlog/mission_log.h"
#include "missionlog/mission_log_recording.h"
#include "pipeline/replay.h"
#include "recordings/bag_recording.h"
#include "recordings/pcap_recording.h"
#include "server/command_line.h"
#include "server/server_config.h"

namespace cleanmap::server {
namespace {

nlohmann::json StatsToJson(const pipeline::ReplayStats& s) {
  return {{"mission", s.mission},
          {"lidar_frames", s.lidar_frames},
          {"floor_frames", s.floor_frames},
          {"laser_scans", s.laser_scans},
          {"rgbd_frames", s.rgbd_frames},
          {"skipped_frames", s.skipped_frames},
          {"detections", s.detections},
          {"leg_detections", s.leg_detections},
          {"rgbd_detections", s.rgbd_detections},
          {"tracks", s.tracks},
          {"dirt_observations", s.dirt_observations},
          {"floor_objects", s.floor_objects},
          {"mission_seconds", s.mission_seconds},
          {"wall_seconds", s.wall_seconds},
          {"real_time_factor", s.wall_seconds > 0 ? s.mission_seconds / s.wall_seconds : 0.0}};
}

ServerConfig ConfigOf(const CommandLine& cl) {
  ServerConfig server = DefaultServerConfig();
  if (const auto path = cl.Optional("--config")) ApplyConfigFile(*path, &server);
  ValidateConfig(server);
  return server;
}

// What a bag does not say for itself: the topics file, the named site, robot and mission, and the
// configured mounts and cameras.
recordings::BagOptions BagOptionsOf(const CommandLine& cl, const ServerConfig& server) {
  recordings::BagOptions o;
  if (const auto topics = cl.Optional("--topics")) o.topics = recordings::ReadBagTopics(*topics);
  o.site_id = cl.Optional("--site").value_or(o.site_id);
  o.robot = cl.Optional("--robot").value_or(o.robot);
  o.mission_id = cl.Optional("--mission").value_or("");
  const pipeline::PipelineConfig& p = server.pipeline;
  o.lidar_mount = p.lidar_mount;
  o.laser_mount = p.laser_mount;
  o.floor_mount = p.floor.extrinsics;
  o.floor_intrinsics = p.floor.intrinsics;
  o.rgbd_mount = p.rgbd_mount;
  o.rgbd_intrinsics = p.rgbd_intrinsics;
  return o;
}

recordings::PcapOptions PcapOptionsOf(const CommandLine& cl, const ServerConfig& server) {
  recordings::PcapOptions o;
  if (const auto path = cl.Optional("--calibration")) {
    o.calibration = recordings::ReadVelodyneCalibration(*path);
  }
  o.site_id = cl.Optional("--site").value_or(o.site_id);
  o.robot = cl.Optional("--robot").value_or(o.robot);
  o.mission_id = cl.Optional("--mission").value_or("");
  o.lidar_mount = server.pipeline.lidar_mount;
  if (const auto cut = cl.Optional("--cut-azimuth")) {
    o.decoder.cut_azimuth_deg = cl.Number("--cut-azimuth", 0);
    if (!(o.decoder.cut_azimuth_deg >= 0 && o.decoder.cut_azimuth_deg < 360)) {
      throw InvalidInput("--cut-azimuth must be in [0, 360) degrees");
    }
  }
  return o;
}

// libpcap's capture files, classic (either byte order, micro- or nanosecond stamps) and pcapng.
bool IsCapture(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  uint8_t magic[4] = {};
  in.read(reinterpret_cast<char*>(magic), sizeof magic);
  const uint32_t m = static_cast<uint32_t>(magic[0]) << 24 | static_cast<uint32_t>(magic[1]) << 16 |
                     static_cast<uint32_t>(magic[2]) << 8 | magic[3];
  return in && (m == 0xa1b2c3d4 || m == 0xd4c3b2a1 || m == 0xa1b23c4d || m == 0x4d3cb2a1 ||
                m == 0x0a0d0d0a);
}

// One positional argument: a folder is a mission log, a file a bag or (by its first bytes) a
// capture.
std::unique_ptr<missionlog::Recording> OpenRecording(
    const std::string& path, const CommandLine& cl, const ServerConfig& server,
    std::vector<std::unique_ptr<missionlog::MissionLog>>* logs) {
  if (std::filesystem::is_regular_file(path)) {
    if (IsCapture(path)) {
      return std::make_unique<recordings::PcapRecording>(path, PcapOptionsOf(cl, server));
    }
    return std::make_unique<recordings::BagRecording>(path, BagOptionsOf(cl, server));
  }
  logs->push_back(std::make_unique<missionlog::MissionLog>(missionlog::ReadMissionLog(path)));
  return std::make_unique<missionlog::MissionLogRecording>(*logs->back());
}

int ReplayCommand(const CommandLine& cl, std::ostream& out) {
  const auto pcap = cl.Optional("--pcap");
  if (cl.positional().empty() && !pcap) {
    throw InvalidInput("give one or more mission log folders or ROS 1 bags, or --pcap");
  }
  const ServerConfig server = ConfigOf(cl);
  pipeline::ReplayOptions options;
  if (const auto until = cl.Optional("--until")) {
    const auto t = ParseInstant(*until);
    if (!t) throw InvalidInput("--until must be an RFC 3339 time or Unix seconds");
    options.until = *t;
  }
  if (cl.Optional("--frames")) {
    options.max_frames = cl.Integer("--frames", 0);
    if (*options.max_frames < 0) throw InvalidInput("--frames must be >= 0");
  }
  // Every recording is opened, and so checked, before the store is opened: a corrupt bag
  // named last stores nothing either.
  std::vector<std::unique_ptr<missionlog::MissionLog>> logs;
  std::vector<std::unique_ptr<missionlog::Recording>> opened;
  if (pcap) {
    opened.push_back(std::make_unique<recordings::PcapRecording>(*pcap, PcapOptionsOf(cl, server)));
  }
  for (const std::string& path : cl.positional()) {
    opened.push_back(OpenRecording(path, cl, server, &logs));
  }
  if (cl.Optional("--mission") && opened.size() > 1) {
    throw InvalidInput("--mission names one mission: give one recording with it");
  }
  mapstore::MapStoreConfig store_config = server.store;
  store_config.path = cl.Required("--db");
  mapstore::MapStore store(store_config);
  pipeline::MissionReplayer replayer(store, server.pipeline);
  const bool bar = ::isatty(STDERR_FILENO) == 1;
  nlohmann::json missions = nlohmann::json::array();
  for (const auto& recording : opened) {
    missions.push_back(StatsToJson(replayer.Replay(*recording, options, std::cerr, bar)));
  }
  out << nlohmann::json{{"missions", missions}}.dump() << "\n";
  return 0;
}

int BagInfoCommand(const CommandLine& cl, std::ostream& out) {
  if (cl.positional().size() != 1) throw InvalidInput("give one ROS 1 bag");
  recordings::BagOptions options = BagOptionsOf(cl, ConfigOf(cl));
  options.require_sensor_topic = false;  // say what the bag has, even if replay would refuse it
  const recordings::BagRecording bag(cl.positional()[0], options);
  out << bag.DescribeJson() << "\n";
  return 0;
}

int PcapInfoCommand(const CommandLine& cl, std::ostream& out) {
  if (cl.positional().size() != 1) throw InvalidInput("give one pcap capture");
  out << recordings::DescribeCaptureJson(cl.positional()[0], PcapOptionsOf(cl, ConfigOf(cl)))
      << "\n";
  return 0;
}

}  // namespace

std::vector<CommandSpec> ReplayCommands() {
  const std::vector<OptionSpec> bag_options = {
      Option("--config",
             "a server config file: its perception and tracker sections, and the "
             "mounts of sensors a bag's tf tree does not place"),
      Option("--topics", "a JSON file naming the bag's topics and frames (docs/recordings.md)"),
      Option("--site", "for a bag without cleanmap's mission record: its site (default: default)"),
      Option("--robot", "... its robot (default: robot)"),
      Option("--mission", "... its mission id (default: the bag's file name)")};
  std::vector<OptionSpec> replay = {
      RequiredOption("--db", "the map store (SQLite file; created when missing)"),
      Option("--until", "stop at this time (RFC 3339 or Unix seconds)"),
      Option("--frames", "stop after this many sensor frames"),
      Option("--pcap", "a raw VLP-16 capture (libpcap) to replay, each revolution a lidar frame"),
      Option("--calibration",
             "the VLP-16's calibration (velodyne_pointcloud YAML) for --pcap; "
             "the manual's angles without it"),
      Option("--cut-azimuth",
             "for --pcap: where one revolution ends and the next begins, "
             "degrees (default 0)")};
  replay.insert(replay.end(), bag_options.begin(), bag_options.end());
  return {{"replay",
           "Replay mission logs and ROS 1 bags through the perception and tracking pipeline "
           "into the store",
           replay, "mission log folders and .bag files", ReplayCommand},
          {"bag-info",
           "A ROS 1 bag's topics, types, counts and times, and how replay would read it (JSON)",
           bag_options, "a .bag file", BagInfoCommand},
          {"pcap-info",
           "A raw VLP-16 capture's packets, revolutions, points per revolution and ring ids (JSON)",
           {Option("--calibration", "the VLP-16's calibration (velodyne_pointcloud YAML)"),
            Option("--cut-azimuth",
                   "where one revolution ends and the next begins, degrees "
                   "(default 0)")},
           "a .pcap file",
           PcapInfoCommand}};
}

}  // namespace cleanmap::server

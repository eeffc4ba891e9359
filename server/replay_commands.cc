#include "server/replay_commands.h"

#include <unistd.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/time_format.h"
#include "missionlog/mission_log.h"
#include "pipeline/replay.h"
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

int ReplayCommand(const CommandLine& cl, std::ostream& out) {
  if (cl.positional().empty()) throw InvalidInput("give one or more mission log folders");
  ServerConfig server = DefaultServerConfig();
  if (const auto path = cl.Optional("--config")) ApplyConfigFile(*path, &server);
  ValidateConfig(server);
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
  mapstore::MapStoreConfig store_config = server.store;
  store_config.path = cl.Required("--db");
  mapstore::MapStore store(store_config);
  pipeline::MissionReplayer replayer(store, server.pipeline);
  const bool bar = ::isatty(STDERR_FILENO) == 1;
  nlohmann::json missions = nlohmann::json::array();
  for (const std::string& dir : cl.positional()) {
    const missionlog::MissionLog log = missionlog::ReadMissionLog(dir);
    missions.push_back(StatsToJson(replayer.Replay(log, options, std::cerr, bar)));
  }
  out << nlohmann::json{{"missions", missions}}.dump() << "\n";
  return 0;
}

}  // namespace

std::vector<CommandSpec> ReplayCommands() {
  return {{"replay",
           "Replay mission logs through the perception and tracking pipeline into the store",
           {RequiredOption("--db", "the map store (SQLite file; created when missing)"),
            Option("--config", "a server config file: its perception and tracker sections"),
            Option("--until", "stop at this time (RFC 3339 or Unix seconds)"),
            Option("--frames", "stop after this many sensor frames")},
           "mission log folders",
           ReplayCommand}};
}

}  // namespace cleanmap::server

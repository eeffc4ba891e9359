#include "server/rgbd_commands.h"

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/input_files.h"
#include "geometry/frames.h"
#include "missionlog/mission_log.h"
#include "perception/floor/image_io.h"
#include "perception/lidar/pcd_parser.h"
#include "perception/rgbd/rgbd_json.h"
#include "perception/rgbd/rgbd_people.h"
#include "pipeline/rgbd_detections.h"
#include "server/floor_commands.h"
#include "server/server_config.h"
#include "sim/rgbd_eval.h"

namespace cleanmap::server {
namespace {

// An organised PCD (an RGB-D camera's cloud, with or without colour) as the frame it came from.
perception::RgbdFrame FrameFromPcd(const std::string& path) {
  RequireInputFile(path, kMaxFrameFileBytes);
  const perception::PcdCloud cloud =
      perception::ParseOrganisedPcd(perception::ReadFileBytes(path), path);
  if (cloud.height < 2 || cloud.width > perception::kMaxImageSide ||
      cloud.height > perception::kMaxImageSide) {
    throw InvalidInput(path + ": not an organised cloud (an RGB-D frame has a HEIGHT > 1)");
  }
  std::vector<perception::ColouredPoint> points;
  points.reserve(cloud.points.size());
  for (const auto& p : cloud.points) points.push_back({p.x, p.y, p.z, p.r, p.g, p.b});
  return perception::FrameFromOrganisedCloud(points, static_cast<int>(cloud.width),
                                             static_cast<int>(cloud.height), cloud.has_rgb);
}

int DetectRgbdCommand(const CommandLine& cl, std::ostream& out) {
  ServerConfig server = DefaultServerConfig();
  if (const auto path = cl.Optional("--config")) ApplyConfigFile(*path, &server);
  ValidateConfig(server);
  const auto& pipeline = server.pipeline;
  perception::RgbdFrame frame;
  const auto depth = cl.Optional("--depth");
  if (cl.positional().size() == 1 && !depth) {
    frame = FrameFromPcd(cl.positional()[0]);  // its own intrinsics, unless given
    if (const auto k = cl.Optional("--intrinsics")) frame.intrinsics = ParseIntrinsics(*k);
  } else if (cl.positional().empty() && depth) {
    if (!cl.Optional("--intrinsics") && !cl.Optional("--config")) {
      throw InvalidInput(
          "--intrinsics fx,fy,cx,cy is required with --depth (or a --config "
          "with an rgbd section)");
    }
    frame.intrinsics = cl.Optional("--intrinsics") ? ParseIntrinsics(*cl.Optional("--intrinsics"))
                                                   : pipeline.rgbd_intrinsics;
    frame.depth = perception::DecodeDepth(perception::ReadFileBytes(*depth), *depth);
    if (const auto color = cl.Optional("--color")) {
      frame.color = perception::DecodeColor(perception::ReadFileBytes(*color), *color);
    }
  } else {
    throw InvalidInput("give either an organised CLOUD.pcd or --depth D.png (not both)");
  }
  const auto upper_body = perception::ReadUpperBodyTemplate(pipeline.upper_body_template);
  const perception::RgbdPeople people =
      perception::DetectRgbdPeople(frame, upper_body, pipeline.rgbd);
  if (const auto picture = cl.Optional("--draw")) {
    std::ofstream file(*picture, std::ios::binary);
    file << perception::EncodePng(perception::DrawRgbdPeople(frame, people));
    if (!file) throw InvalidInput(*picture + ": cannot write");
  }
  nlohmann::json body = perception::RgbdPeopleToJson(people);
  body["intrinsics"] = {{"fx", frame.intrinsics.fx},
                        {"fy", frame.intrinsics.fy},
                        {"cx", frame.intrinsics.cx},
                        {"cy", frame.intrinsics.cy}};
  out << body.dump() << "\n";
  return 0;
}

nlohmann::json RgbdEvalToJson(const sim::RgbdDetectorEval& e) {
  return {{"detections", e.detections},
          {"precision", e.precision()},
          {"in_view", e.in_view},
          {"recall", e.recall()},
          {"range_bias_m", e.range_bias()},
          {"range_std_m", e.range_std()},
          {"bearing_bias_rad", e.bearing_bias()},
          {"bearing_std_rad", e.bearing_std()}};
}

// Both detectors on every forward-camera frame of simulated logs, scored against their truth.
int EvalRgbdCommand(const CommandLine& cl, std::ostream& out) {
  if (cl.positional().empty()) throw InvalidInput("name at least one mission log folder");
  ServerConfig server = DefaultServerConfig();
  if (const auto path = cl.Optional("--config")) ApplyConfigFile(*path, &server);
  ValidateConfig(server);
  const pipeline::PipelineConfig& pipeline = server.pipeline;
  sim::RgbdEvalConfig config;
  config.every = cl.Integer("--every", config.every);
  config.max_range_m = cl.Number("--max-range", config.max_range_m);
  if (config.every < 1 || !(config.max_range_m > config.min_range_m)) {
    throw InvalidInput("--every must be at least 1 and --max-range above 0.5 m");
  }
  const auto upper_body = perception::ReadUpperBodyTemplate(pipeline.upper_body_template);
  std::map<std::string, sim::RgbdDetectorEval> total;
  for (const std::string& dir : cl.positional()) {
    const missionlog::MissionLog log = missionlog::ReadMissionLog(dir);
    if (!log.info.rgbd_mount) throw InvalidInput(dir + ": the log has no forward camera");
    const geometry::Extrinsics mount = *log.info.rgbd_mount;
    const auto perceive = [&](double t, const geometry::Pose2D& robot,
                              const perception::RgbdFrame& frame) {
      const auto people = perception::DetectRgbdPeople(frame, upper_body, pipeline.rgbd);
      const auto found = pipeline::RgbdDetectionsInMap(
          people, geometry::MapFromSensor(robot, mount), t, pipeline.rgbd);
      return std::map<std::string, std::vector<maps::Detection>>{{"upper_body", found.upper_bodies},
                                                                 {"rgbd_legs", found.legs}};
    };
    for (const auto& [name, e] : sim::EvaluateRgbdDetectors(log, perceive, config)) {
      total[name].Add(e);
    }
  }
  nlohmann::json body = {{"max_range_m", config.max_range_m}};
  for (const auto& [name, e] : total) body[name] = RgbdEvalToJson(e);
  out << body.dump() << "\n";
  return 0;
}

}  // namespace

std::vector<CommandSpec> RgbdCommands() {
  return {
      {"detect-rgbd",
       "Upper bodies and leg pairs in one forward RGB-D frame (JSON, camera frame): an "
       "organised CLOUD.pcd, or --depth with optional --color",
       {Option("--depth", "D.png: 16-bit depth, millimetres"),
        Option("--color", "C.png: 8-bit colour registered to depth (legs' histograms)"),
        Option("--intrinsics", "fx,fy,cx,cy in pixels (a cloud's are fitted to it)"),
        Option("--config", "a server config file: its rgbd section"),
        Option("--draw", "write a picture of what was found here (PNG: depth, never colour)")},
       "[CLOUD.pcd]",
       DetectRgbdCommand},
      {"eval-rgbd",
       "Score the forward camera's detectors frame by frame on simulated mission logs: "
       "precision, recall of the people in view, and their range and bearing errors",
       {Option("--config", "a server config file: its rgbd section"),
        Option("--every", "every n-th forward-camera frame (default 1)"),
        Option("--max-range", "camera-to-person distance that counts for recall, m (default 5)")},
       "mission log folders (with truth/ and rgbd/)",
       EvalRgbdCommand}};
}

}  // namespace cleanmap::server

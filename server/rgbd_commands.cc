#include "server/rgbd_commands.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/input_files.h"
#include "perception/floor/image_io.h"
#include "perception/lidar/pcd_parser.h"
#include "perception/rgbd/rgbd_json.h"
#include "perception/rgbd/rgbd_people.h"
#include "server/floor_commands.h"
#include "server/server_config.h"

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

}  // namespace

std::vector<CommandSpec> RgbdCommands() {
  return {{"detect-rgbd",
           "Upper bodies and leg pairs in one forward RGB-D frame (JSON, camera frame): an "
           "organised CLOUD.pcd, or --depth with optional --color",
           {Option("--depth", "D.png: 16-bit depth, millimetres"),
            Option("--color", "C.png: 8-bit colour registered to depth (legs' histograms)"),
            Option("--intrinsics", "fx,fy,cx,cy in pixels (a cloud's are fitted to it)"),
            Option("--config", "a server config file: its rgbd section"),
            Option("--draw", "write a picture of what was found here (PNG: depth, never colour)")},
           "[CLOUD.pcd]",
           DetectRgbdCommand}};
}

}  // namespace cleanmap::server

#include "server/sim_commands.h"

#include <date/tz.h>
#include <unistd.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/errors.h"
#include "missionlog/mission_log.h"
#include "recordings/mission_bag.h"
#include "server/command_line.h"
#include "sim/mission_simulator.h"

namespace cleanmap::server {
namespace {

// The library's 20-minute missions write about 5.5 GB of lidar frames each; the command's
// default is a mission a newcomer can afford (about 1.4 GB), and says the size before writing.
constexpr double kNewcomerMissionMinutes = 5;

int SimCommand(const CommandLine& cl, std::ostream& out) {
  sim::SimulationConfig c;
  c.mission_minutes = kNewcomerMissionMinutes;
  c.site = cl.Optional("--site").value_or(c.site);
  c.days = cl.Integer("--days", c.days);
  c.seed = static_cast<unsigned>(cl.Integer("--seed", static_cast<int>(c.seed)));
  c.timezone = cl.Optional("--timezone").value_or(c.timezone);
  c.first_day = cl.Optional("--start").value_or(c.first_day);
  if (const auto hours = cl.Optional("--mission-hours")) {
    c.mission_hours.clear();
    std::stringstream list(*hours);
    for (std::string item; std::getline(list, item, ',');) {
      try {
        c.mission_hours.push_back(std::stod(item));
      } catch (const std::exception&) {
        throw InvalidInput("--mission-hours must be a list of hours like 7,13.5");
      }
    }
  }
  c.mission_minutes = cl.Number("--mission-minutes", c.mission_minutes);
  c.lidar_hz = cl.Number("--lidar-hz", c.lidar_hz);
  c.floor_hz = cl.Number("--floor-hz", c.floor_hz);
  c.scan2d_hz = cl.Number("--scan-hz", c.scan2d_hz);
  c.rgbd_hz = cl.Number("--rgbd-hz", c.rgbd_hz);
  c.rgbd_width = cl.Integer("--rgbd-width", c.rgbd_width);
  c.azimuth_step_deg = cl.Number("--azimuth-step", c.azimuth_step_deg);
  c.floor_width = cl.Integer("--floor-width", c.floor_width);
  c.spills_per_mission = cl.Integer("--spills", c.spills_per_mission);
  c.objects_per_mission = cl.Integer("--objects", c.objects_per_mission);
  try {
    date::locate_zone(c.timezone);
  } catch (const std::exception&) {
    throw InvalidInput("unknown time zone '" + c.timezone + "'");
  }
  const auto bag_compression = cl.Optional("--bag");
  if (bag_compression) recordings::CheckBagCompression(*bag_compression);
  // Progress and the size warning on stderr, like replay; the summary stays alone on stdout.
  const auto summary =
      sim::Simulate(c, cl.Required("--out"), std::cerr, ::isatty(STDERR_FILENO) == 1);
  // The same missions as the ROS 1 bags a robot would have recorded (recordings/mission_bag.h).
  if (bag_compression) {
    recordings::MissionBagOptions bag;
    bag.compression = *bag_compression;
    for (const auto& dir : summary.missions) {
      recordings::WriteMissionBag(missionlog::ReadMissionLog(dir), dir.string() + ".bag", bag);
    }
  }
  out << nlohmann::json{{"missions", summary.missions.size()},
                        {"lidar_frames", summary.lidar_frames},
                        {"floor_frames", summary.floor_frames},
                        {"laser_scans", summary.scans},
                        {"rgbd_frames", summary.rgbd_frames},
                        {"people", summary.people}}
             .dump()
      << "\n";
  return 0;
}

}  // namespace

std::vector<CommandSpec> SimCommands() {
  return {{"sim",
           "Simulate cleaning missions at a generated site: mission logs with ground truth "
           "(docs/mission_log.md)",
           {Option("--site", "supermarket (default), airport or warehouse"),
            Option("--days", "days of missions"), RequiredOption("--out", "output folder"),
            Option("--seed", "random seed"), Option("--start", "first day, YYYY-MM-DD"),
            Option("--timezone", "IANA time zone of the site"),
            Option("--mission-hours", "local start hours, comma-separated (e.g. 7,13)"),
            Option("--mission-minutes", "mission length (default 5)"),
            Option("--lidar-hz", "3D lidar rate"), Option("--floor-hz", "floor camera rate"),
            Option("--scan-hz", "2D laser rate"),
            Option("--rgbd-hz", "forward RGB-D camera rate, depth frames only (default 0: none)"),
            Option("--rgbd-width", "forward camera image width, pixels (default 320)"),
            Option("--azimuth-step", "lidar azimuth resolution, degrees"),
            Option("--floor-width", "floor camera image width, pixels"),
            Option("--spills", "spills per mission"),
            Option("--objects", "objects on the floor per mission"),
            Option("--bag",
                   "also write each mission as a ROS 1 bag, LOG.bag beside its log, "
                   "with chunks compressed by none, bz2 or lz4")},
           "",
           SimCommand}};
}

}  // namespace cleanmap::server

// The mission simulator behind `cleanmap sim`: mission logs (docs/mission_log.md) of a robot
// cleaning a generated site, with the truth beside them. The site's people follow its routines
// (crowd.h); spills and lost objects are strewn along the stretch of its loop the robot covers;
// the VLP-16, the 2D laser, the floor camera and the forward camera are rendered from the
// robot's pose.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace cleanmap::sim {

struct SimulationConfig {
  std::string site = "supermarket";  // supermarket | airport | warehouse
  std::string timezone = "Europe/Rome";
  std::string first_day = "2026-12-07";  // local date of the first day (a Monday)
  int days = 1;
  std::vector<double> mission_hours = {7.0, 13.0};  // local start times
  double mission_minutes = 20;
  double robot_speed = 0.6;       // m/s
  double lidar_hz = 10;           // 0: no lidar frames
  double azimuth_step_deg = 0.2;  // VLP-16 firing step
  double floor_hz = 1;            // 0: no floor frames
  double scan2d_hz = 10;          // 2D laser scans (0: none)
  int floor_width = 640;          // px; height is 3/4 of it, intrinsics scale with it
  // The forward RGB-D camera (0.55 m, looking ahead): depth frames only, as FLOBOT recorded
  // (docs/privacy.md). 0: none; rendering costs about 15 ms a frame at 320 px.
  double rgbd_hz = 0;
  int rgbd_width = 320;
  int spills_per_mission = 4;   // spills near the cleaning route, before or during a mission
  int objects_per_mission = 3;  // things left on the floor near the route, later picked up
  unsigned seed = 1;
};

struct SimulationSummary {
  std::vector<std::filesystem::path> missions;
  int lidar_frames = 0, floor_frames = 0, scans = 0, rgbd_frames = 0, people = 0;
};

// Throws InvalidInput naming the option that is out of range.
void ValidateSimulationConfig(const SimulationConfig& config);

// About how many bytes the logs of `config` take on disk, for a warning before they are written:
// lidar frames are float32 x, y, z, intensity for nearly every one of the VLP-16's 16 x
// 360 / azimuth_step beams (walls answer most), floor frames two PNGs of about 2.5 bytes a pixel.
struct LogSizeEstimate {
  double lidar_bytes = 0, floor_bytes = 0;
  double total() const { return lidar_bytes + floor_bytes; }
};
LogSizeEstimate EstimateLogSize(const SimulationConfig& config);

// Writes one mission log directory per mission under `out`, telling `progress` the estimated
// size first and then how far each mission is (a redrawn line when `progress_bar`). Throws
// InvalidInput for a bad config.
SimulationSummary Simulate(const SimulationConfig& config, const std::filesystem::path& out,
                           std::ostream& progress, bool progress_bar = false);

}  // namespace cleanmap::sim

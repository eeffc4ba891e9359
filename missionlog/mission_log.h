// The recorded-mission directory format (docs/mission_log.md): what `cleanmap sim` writes and
// `cleanmap replay` reads.
//
//   DIR/mission.json      site, mission, sensor mounts and intrinsics (format version 1)
//   DIR/poses.csv         t,x,y,yaw                         robot poses, map frame
//   DIR/lidar/index.csv   t,file                            one .bin (float32 x y z i) or .pcd per
//   frame DIR/floor/index.csv   t,color,depth                     PNG pairs (8-bit colour, 16-bit
//   depth mm) DIR/rgbd/index.csv    t,depth                           forward camera, 16-bit depth
//   PNGs DIR/truth/people.csv  track_id,t,x,y                    optional ground truth
//   DIR/truth/dirt.csv    x,y,radius                        spills on the floor during the mission
//   DIR/truth/walls.csv   min_x,min_y,max_x,max_y,height    fixed structure
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "geometry/frames.h"
#include "mapstore/types.h"
#include "perception/floor/floor_types.h"
#include "perception/laser/laser_scan.h"

namespace cleanmap::missionlog {

struct MissionLogInfo {
  maps::Site site;
  // The site's cleaning zones as the recording robot knew them (optional, `site.zones`):
  // a replay gives the site those it does not have yet, and never changes an operator's zones.
  std::vector<maps::Zone> zones;
  std::string mission_id, robot;
  double start_t = 0, end_t = 0;
  geometry::Extrinsics lidar_mount;
  geometry::Extrinsics floor_mount;
  perception::CameraIntrinsics floor_intrinsics;
  std::optional<geometry::Extrinsics> laser_mount;  // the 2D laser, when the log has scans
  // The forward RGB-D camera (`forward_camera`), when the log has its frames.
  std::optional<geometry::Extrinsics> rgbd_mount;
  perception::CameraIntrinsics rgbd_intrinsics;
};

struct LidarFrameRef {
  double t = 0;
  std::string file;  // relative to lidar/
};

struct FloorFrameRef {
  double t = 0;
  std::string color, depth;  // relative to floor/
};

// A forward-camera frame: its depth only. Its colour is never recorded (docs/privacy.md), so a
// replay pairs legs by their distance alone.
struct RgbdFrameRef {
  double t = 0;
  std::string depth;  // relative to rgbd/
};

// A scan's row in scan2d.csv: read when it is replayed, so a long mission's scans are never all
// in memory.
struct Scan2dRef {
  double t = 0;
  std::streamoff offset = 0;  // of the row in scan2d.csv
};

struct MissionLog {
  std::filesystem::path dir;
  MissionLogInfo info;
  std::vector<maps::Pose> poses;
  std::vector<LidarFrameRef> lidar;
  std::vector<FloorFrameRef> floor;
  std::vector<Scan2dRef> scans;
  std::vector<RgbdFrameRef> rgbd;
};

// Reads the index files (not the frames). Throws InvalidInput naming the file and line.
MissionLog ReadMissionLog(const std::filesystem::path& dir);

// Where a frame named in an index is: `folder`/`file` inside the log. InvalidInput for a name
// that leads out of the log (an absolute path, "..", a symlink to elsewhere): a log handed over
// from a robot must not make the replay read, and echo, any other file of this machine.
std::string FramePath(const MissionLog& log, const std::string& folder, const std::string& file);

// Reads scans of a log's scan2d.csv by reference; InvalidInput for a corrupt row.
class Scan2dReader {
 public:
  explicit Scan2dReader(const MissionLog& log);
  perception::LaserScan Read(const Scan2dRef& ref);

 private:
  std::ifstream in_;
  std::string path_;
};

void WriteMissionInfo(const std::filesystem::path& dir, const MissionLogInfo& info);
// mission.json's text, and back: how a ROS bag written by cleanmap carries the same facts.
// InvalidInput naming `where`.
std::string MissionInfoJson(const MissionLogInfo& info);
MissionLogInfo ParseMissionInfo(const std::string& text, const std::string& where);

}  // namespace cleanmap::missionlog

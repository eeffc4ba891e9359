// A recorded mission, whatever recorded it: a mission-log folder (mission_log.h), a ROS 1 bag or
// a raw VLP-16 capture (recordings/). Replay (pipeline/replay.h) puts any of them through the one
// ingest pipeline; a source only says what the mission was and hands over its frames decoded.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "common/errors.h"
#include "mapstore/types.h"
#include "missionlog/mission_log.h"
#include "perception/floor/floor_types.h"
#include "perception/laser/laser_scan.h"
#include "perception/lidar/lidar_types.h"

namespace cleanmap::missionlog {

enum class Sensor { kLidar, kFloor, kLaser, kRgbd };

// One frame of one sensor: its time (UTC seconds) and its index among that sensor's frames.
struct RecordedFrame {
  double t = 0;
  Sensor sensor = Sensor::kLidar;
  size_t index = 0;
};

// A floor-camera frame, decoded, with the bytes it was recorded as when it is to be kept (PNG;
// empty otherwise).
struct RecordedFloorImages {
  perception::ColorImage color;
  perception::DepthImage depth;
  std::string color_png, depth_png;
};

// A forward-camera frame, decoded; its colour is empty when none was recorded.
struct RecordedRgbdImages {
  perception::DepthImage depth;
  perception::ColorImage color;
};

class Recording {
 public:
  virtual ~Recording() = default;

  // The site, mission, sensor mounts and intrinsics.
  virtual const MissionLogInfo& info() const = 0;
  // The robot's poses in the map frame, in time order.
  virtual const std::vector<maps::Pose>& poses() const = 0;
  // Every frame: lidar, then floor, laser and forward-camera frames, each sensor's in time order.
  virtual std::vector<RecordedFrame> Frames() const = 0;

  // Read and decode one frame. Called from several threads at once. InvalidInput for a frame
  // that cannot be used (replay skips it), UnreadableRecording (common/errors.h) for a
  // recording that cannot be read any further.
  virtual perception::LidarCloud ReadLidar(size_t index) = 0;
  virtual perception::LaserScan ReadScan(size_t index) = 0;
  virtual RecordedRgbdImages ReadRgbd(size_t index) = 0;
  virtual RecordedFloorImages ReadFloor(size_t index, bool keep_png) = 0;
  // What the recording is, for messages: its path.
  virtual std::string Name() const = 0;
};

}  // namespace cleanmap::missionlog

// Recorded missions (missionlog/recording.h: mission logs, ROS bags, VLP-16 captures) through the
// one ingest pipeline (frame_ingest.h), into the map store. A mission is buffered and stored in one
// transaction when its replay ends, replacing what was stored for it: replaying twice counts it
// once, and an interrupted replay leaves nothing half-done. Frames are read, decoded and perceived
// on worker threads a few frames ahead; the store, the tracker, online learning and the static map
// take them in time order.
#pragma once

#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "mapstore/map_store.h"
#include "missionlog/mission_log.h"
#include "missionlog/recording.h"
#include "pipeline/frame_ingest.h"
#include "pipeline/mission_writer.h"
#include "pipeline/pipeline_config.h"

namespace cleanmap::pipeline {

struct ReplayOptions {
  std::optional<double> until;    // replay frames up to this instant (UTC seconds)
  std::optional<int> max_frames;  // at most this many frames (lidar, laser and floor)
  int lookahead_frames = 6;       // frames perceived ahead of the one being stored
};

struct ReplayStats {
  std::string mission;
  int lidar_frames = 0, floor_frames = 0, laser_scans = 0, rgbd_frames = 0, skipped_frames = 0;
  int detections = 0, leg_detections = 0, rgbd_detections = 0, tracks = 0, dirt_observations = 0,
      floor_objects = 0;
  double mission_seconds = 0, wall_seconds = 0;
  std::vector<std::string> problems;  // one line per skipped frame
};

// One pipeline for all the missions of a replay: the static map and online learning go on from
// one mission to the next, as they do in a server.
class MissionReplayer {
 public:
  MissionReplayer(mapstore::MapStore& store, const PipelineConfig& config);

  // Sensor mounts and camera intrinsics come from the recording. InvalidInput from one frame
  // skips it; any other error (UnreadableRecording, say) ends the replay with nothing of the
  // mission stored.
  ReplayStats Replay(missionlog::Recording& recording, const ReplayOptions& options,
                     std::ostream& progress, bool progress_bar);
  ReplayStats Replay(const missionlog::MissionLog& log, const ReplayOptions& options,
                     std::ostream& progress, bool progress_bar);
  FrameIngest& ingest() { return ingest_; }

 private:
  // The log's zones the site has no zone of that name for (an operator's edits stay).
  void AddMissingZones(const missionlog::MissionLogInfo& info);

  mapstore::MapStore& store_;
  BufferedMissionWriter writer_;
  FrameIngest ingest_;
};

}  // namespace cleanmap::pipeline

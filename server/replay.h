// `cleanmap replay`: recorded missions (server/mission_log.h) through the same perception and
// tracking pipeline as the live server, into the map store. A mission is stored in one
// transaction when its replay ends, replacing what was stored for it: replaying twice counts it
// once, and an interrupted replay leaves nothing half-done.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "mapstore/map_store.h"
#include "perception/floor/floor_pipeline.h"
#include "perception/laser/leg_detector.h"
#include "perception/lidar/human_detector.h"
#include "pipeline/mission_tracking.h"
#include "server/mission_log.h"

namespace cleanmap::server {

struct ReplayConfig {
  perception::HumanDetectorConfig lidar;
  pipeline::MissionTrackingConfig tracking;
  perception::FloorPipelineConfig floor;  // camera intrinsics and mount come from the log
  perception::LegDetectorConfig legs;     // the 2D laser's people; its mount comes from the log
  std::optional<double> until;            // replay frames up to this instant (UTC seconds)
  std::optional<int> max_frames;          // at most this many frames (lidar, laser and floor)
  mapstore::StaticMapConfig static_map;   // the site's OctoMap
  int static_map_every = 10;              // every n-th lidar frame goes into it (0: none)
};

struct ReplayStats {
  std::string mission;
  int lidar_frames = 0, floor_frames = 0, laser_scans = 0, skipped_frames = 0;
  int detections = 0, leg_detections = 0, tracks = 0, dirt_observations = 0, floor_objects = 0;
  double mission_seconds = 0, wall_seconds = 0;
  std::vector<std::string> problems;  // one line per skipped frame
};

ReplayStats ReplayMission(const MissionLog& log, mapstore::MapStore& store,
                          const ReplayConfig& config, std::ostream& progress, bool progress_bar);

int ReplayCommand(const std::vector<std::string>& args, std::ostream& out);

}  // namespace cleanmap::server

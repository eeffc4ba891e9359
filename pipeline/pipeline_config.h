// Everything the ingest pipeline needs to know, one struct for the server and for replay: the
// detectors and where their sensors sit on the robot, the tracker, online learning and the
// static map. server/server_config.cc maps the config file's keys onto it.
#pragma once

#include "geometry/frames.h"
#include "maps/static_map.h"
#include "perception/floor/floor_pipeline.h"
#include "perception/laser/leg_detector.h"
#include "perception/lidar/human_detector.h"
#include "perception/rgbd/rgbd_people.h"
#include "pipeline/mission_tracking.h"
#include "pipeline/online_learning.h"

namespace cleanmap::pipeline {

struct PipelineConfig {
  perception::HumanDetectorConfig lidar;  // model, threshold and clustering of the 3D lidar
  // Lidar pose in the robot frame (frames.h); the paper's VLP-16 sits 0.8 m above the floor.
  geometry::Extrinsics lidar_mount{Eigen::Vector3d(0.0, 0.0, 0.8)};
  perception::LegDetectorConfig legs;     // the 2D laser's leg detector
  geometry::Extrinsics laser_mount;       // 2D laser pose in the robot frame
  perception::FloorPipelineConfig floor;  // the floor camera and its pipeline
  // The forward RGB-D camera: its people detectors, its intrinsics (for frames that do not say)
  // and its pose in the robot frame (the paper's Xtion looks ahead from 0.55 m).
  perception::RgbdPeopleConfig rgbd;
  perception::CameraIntrinsics rgbd_intrinsics;
  geometry::Extrinsics rgbd_mount{Eigen::Vector3d(0.35, 0.0, 0.55)};
  std::string upper_body_template = "data/models/rgbd/upper_body_template.yaml";
  MissionTrackingConfig tracking;    // detectors and tracker of the trajectory pipeline
  OnlineLearningConfig learning;     // off unless configured
  maps::StaticMapConfig static_map;  // the sites' OctoMaps from lidar frames
  int static_map_every = 10;         // every n-th lidar frame of a site (0: none)
  // Lidar returns on the site's mapped structure (tracking.structure's notion of it: columns of
  // the static map, as mapped when the mission's first lidar frame came, so a mission replayed
  // on the same map is perceived the same) are left out before people are looked for
  // (perception/lidar/background.h): those within structure_margin_m of a column's centre, so
  // that a face's returns on the cell beside its own go too.
  bool subtract_structure = true;
  double structure_margin_m = 0.1;
};

}  // namespace cleanmap::pipeline

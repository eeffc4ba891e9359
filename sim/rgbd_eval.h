// How well the forward camera's detectors place people, frame by frame on a simulated mission,
// against the simulator's truth (truth/people.csv, seen past walls and shelves as people_eval.h
// judges it): which detections fall on a true person, which people in the camera's view were
// found, and how far off the detections are in range and bearing from the camera, which is what
// the tracker's polar noise model for each detector describes. bench/rgbd_calibration.sh measures
// the detectors' offsets and noise with it, on missions the people scores never use.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "geometry/pose.h"
#include "maps/mission_data.h"
#include "missionlog/mission_log.h"
#include "perception/rgbd/rgbd_people.h"

namespace cleanmap::sim {

struct RgbdEvalConfig {
  double match_m = 0.6;        // a detection this close to a true person is on them
  double min_range_m = 0.5;    // people counted for recall: this far from the camera...
  double max_range_m = 5.0;    // ...to this far...
  double half_fov_rad = 0.45;  // ...and within this bearing of its axis (the Xtion's is 0.5)
  int every = 1;               // every n-th forward-camera frame of the log
};

// Sums for one detector; the figures are derived from them.
struct RgbdDetectorEval {
  int detections = 0, on_people = 0;  // all, and those on a true person
  int in_view = 0, found = 0;         // (person, frame) pairs in view, and those detected
  // Over the detections on people: detection minus truth, range (m) and bearing (rad).
  double range_sum = 0, range_sq = 0, bearing_sum = 0, bearing_sq = 0;

  double precision() const;
  double recall() const;
  double range_bias() const;
  double range_std() const;
  double bearing_bias() const;
  double bearing_std() const;
  void Add(const RgbdDetectorEval& other);
};

// One frame through the detectors: map-frame detections by detector name, each with the
// camera's map pose as sensor_x, sensor_y, sensor_yaw (pipeline::RgbdDetectionsInMap).
using RgbdPerceive = std::function<std::map<std::string, std::vector<maps::Detection>>(
    double t, const geometry::Pose2D& robot, const perception::RgbdFrame& frame)>;

// InvalidInput unless the log has forward-camera frames and truth/people.csv.
std::map<std::string, RgbdDetectorEval> EvaluateRgbdDetectors(const missionlog::MissionLog& log,
                                                              const RgbdPerceive& perceive,
                                                              const RgbdEvalConfig& config);

}  // namespace cleanmap::sim

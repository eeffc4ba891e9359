// How well the lidar detector does frame by frame on a simulated mission, against the people the
// robot could see (people_eval.h's visible truth): before tracking, so what the tracker is given
// is measured on its own. A visible person within range has a candidate when a cluster that
// passed the volume filter is centred near them, and is detected when such a cluster was also
// classified a person; a person-classified cluster near nobody is a false detection.
//
// The truth's sight test knows walls and shelves, not the other people, trolleys and suitcases
// that hide someone from the lidar. So each person in sight is also checked against the frame
// itself: observable when enough returns above the floor fall on their footprint, spanning
// enough height for any detector to call them a person (as lidar benchmarks count only boxes
// with points in them). Both recalls are reported.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "maps/static_map.h"
#include "missionlog/mission_log.h"
#include "perception/lidar/background.h"
#include "perception/lidar/human_detector.h"

namespace cleanmap::sim {

struct DetectorEvalConfig {
  double range_m = 15.0;     // people farther from the lidar are not counted...
  double min_range_m = 1.0;  // ...nor those nearer: touching the robot, under the lowest beam
  double match_m = 0.5;      // a cluster centred this close to a person is on them
  int every = 5;             // every n-th lidar frame of the log
  // Observable: at least this many returns within footprint_m of the person (horizontally) and
  // above the ground, spanning at least min_extent_m of height.
  int min_returns = 10;
  double footprint_m = 0.35, min_extent_m = 0.5;
};

// An observable person with no candidate on them, with what was near: why a candidate was
// missed (`cleanmap eval-lidar --misses`).
struct MissedPerson {
  double t = 0.0;
  std::string person;                // the truth's track id
  double x = 0.0, y = 0.0;           // map frame
  double range_m = 0.0;              // from the lidar
  int returns = 0;                   // above the ground within the footprint
  double nearest_person_m = 0.0;     // another truth person (infinity: none in the frame)
  double nearest_candidate_m = 0.0;  // any candidate's centre (infinity: none)
};

struct DetectorEval {
  int frames = 0;
  int visible = 0;         // (person, frame) pairs within range and sight
  int with_candidate = 0;  // ... with a candidate on them
  int detected = 0;        // ... with a person-classified candidate on them
  int observable = 0, observable_with_candidate = 0, observable_detected = 0;
  int candidates = 0, candidates_on_nobody = 0;
  int false_detections = 0;  // person-classified candidates on nobody
  // By bearing from the nearest sensor axis, [0, 15), [15, 30), [30, 45] degrees: a person on
  // an axis shows the sensor's x-y box only their depth.
  std::array<int, 3> visible_by_bearing{}, candidate_by_bearing{};
  std::vector<MissedPerson> misses;  // observable, without a candidate

  double candidate_recall() const;
  double observable_candidate_recall() const;
  double observable_recall() const;
  double precision() const;  // of person-classified candidates
  double recall() const;     // of visible people
  double f1() const;
  void Add(const DetectorEval& other);
};

// Reads the log's lidar frames (every config.every-th) and runs `detector` on each, at the log's
// lidar mount; with `is_structure`, on the returns off the structure (as the pipeline does,
// FrameIngest), while what is observable is judged on every return.
DetectorEval EvaluateLidarDetector(const missionlog::MissionLog& log,
                                   const perception::HumanDetector& detector,
                                   const DetectorEvalConfig& config,
                                   const perception::IsStructure& is_structure = {});

// The site's fixed structure as the log's own lidar frames map it (every `every`-th frame, every
// 4th return, as the pipeline's static map takes them): the map of a site the robot has cleaned.
maps::StructureGrid MappedStructure(const missionlog::MissionLog& log,
                                    const maps::StaticMapConfig& map, int every,
                                    double min_extent_m, double max_free_share);

}  // namespace cleanmap::sim

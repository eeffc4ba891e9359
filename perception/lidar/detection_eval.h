// Scoring a detector against labelled 3D boxes, the protocol of the paper's Table 3: per frame,
// detections (candidates the classifier called people) are matched one-to-one to ground-truth
// boxes with axis-aligned 3D IoU >= 0.5, greedily by IoU; candidates it rejected are true
// negatives unless they overlap a person.
//   accuracy = (TP + TN) / (TP + TN + FP + FN), precision = TP / (TP + FP),
//   recall = TP / (TP + FN), F1 = 2 TP / (2 TP + FP + FN).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "perception/lidar/lidar_types.h"

namespace cleanmap::perception {

double BoxIou(const Box3& a, const Box3& b);

struct ScoredCandidate {
  Box3 box;
  bool predicted_person = false;
};

struct DetectionScore {
  int true_positives = 0, false_positives = 0, true_negatives = 0, false_negatives = 0;
  double accuracy() const;
  double precision() const;
  double recall() const;
  double f1() const;
  void Add(const DetectionScore& other);
};

DetectionScore ScoreFrame(const std::vector<Box3>& truth,
                          const std::vector<ScoredCandidate>& candidates, double iou = 0.5);

// L-CAS 3D people labels: one line per object, `category cx cy cz minx miny minz maxx maxy maxz
// visibility`; only `pedestrian` lines are people (groups are not single persons).
std::vector<Box3> ReadLcasLabels(const std::string& path);
// CSV `frame,min_x,min_y,min_z,max_x,max_y,max_z` (frame: the cloud file's name without folder
// or extension): boxes per frame.
std::map<std::string, std::vector<Box3>> ReadBoxCsv(const std::string& path);

}  // namespace cleanmap::perception

// CLEAR-MOT scores of tracker output against ground-truth trajectories (Bernardin & Stiefelhagen,
// 2008): per frame, correspondences from the previous frame are kept while still within the
// distance threshold, the rest are matched greedily by distance; then
//   MOTA = 1 - (misses + false positives + identity switches) / ground-truth objects,
//   MOTP = mean distance of the matched pairs (metres).
#pragma once

#include <map>
#include <vector>

namespace cleanmap::perception {

struct MotObject {
  int id;
  double x, y;
};
// Frames keyed by time; both sides must use the same times (e.g. the detection times).
using MotFrames = std::map<double, std::vector<MotObject>>;

struct ClearMot {
  int frames = 0;
  int ground_truth = 0;  // object instances over all frames
  int matches = 0;
  int misses = 0;
  int false_positives = 0;
  int identity_switches = 0;
  double total_distance = 0.0;
  double mota() const;
  double motp() const;
};

ClearMot ScoreClearMot(const MotFrames& truth, const MotFrames& hypotheses, double threshold = 0.5);

}  // namespace cleanmap::perception

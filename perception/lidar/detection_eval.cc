#include "perception/lidar/detection_eval.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <tuple>

#include "common/errors.h"

namespace cleanmap::perception {

double BoxIou(const Box3& a, const Box3& b) {
  const Eigen::Vector3f lo = a.min.cwiseMax(b.min), hi = a.max.cwiseMin(b.max);
  const Eigen::Vector3f overlap = (hi - lo).cwiseMax(0.0f);
  const double intersection = double(overlap.x()) * overlap.y() * overlap.z();
  const auto volume = [](const Box3& box) {
    const Eigen::Vector3f s = box.size().cwiseMax(0.0f);
    return double(s.x()) * s.y() * s.z();
  };
  const double uni = volume(a) + volume(b) - intersection;
  return uni > 0.0 ? intersection / uni : 0.0;
}

double DetectionScore::accuracy() const {
  const int all = true_positives + true_negatives + false_positives + false_negatives;
  return all > 0 ? double(true_positives + true_negatives) / all : 0.0;
}
double DetectionScore::precision() const {
  const int p = true_positives + false_positives;
  return p > 0 ? double(true_positives) / p : 0.0;
}
double DetectionScore::recall() const {
  const int t = true_positives + false_negatives;
  return t > 0 ? double(true_positives) / t : 0.0;
}
double DetectionScore::f1() const {
  const int d = 2 * true_positives + false_positives + false_negatives;
  return d > 0 ? 2.0 * true_positives / d : 0.0;
}
void DetectionScore::Add(const DetectionScore& o) {
  true_positives += o.true_positives;
  false_positives += o.false_positives;
  true_negatives += o.true_negatives;
  false_negatives += o.false_negatives;
}

DetectionScore ScoreFrame(const std::vector<Box3>& truth,
                          const std::vector<ScoredCandidate>& candidates, double iou) {
  // Greedy one-to-one matching of detections to truth, highest IoU first.
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t c = 0; c < candidates.size(); ++c) {
    if (!candidates[c].predicted_person) continue;
    for (size_t t = 0; t < truth.size(); ++t) {
      const double v = BoxIou(candidates[c].box, truth[t]);
      if (v >= iou) pairs.emplace_back(v, c, t);
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
  std::vector<bool> used_candidate(candidates.size()), used_truth(truth.size());
  DetectionScore score;
  for (const auto& [v, c, t] : pairs) {
    if (used_candidate[c] || used_truth[t]) continue;
    used_candidate[c] = used_truth[t] = true;
    ++score.true_positives;
  }
  for (size_t c = 0; c < candidates.size(); ++c) {
    if (candidates[c].predicted_person) {
      if (!used_candidate[c]) ++score.false_positives;
      continue;
    }
    bool overlaps_person = false;
    for (const Box3& t : truth)
      overlaps_person = overlaps_person || BoxIou(candidates[c].box, t) >= iou;
    if (!overlaps_person) ++score.true_negatives;  // a missed person counts once, below
  }
  for (size_t t = 0; t < truth.size(); ++t) score.false_negatives += !used_truth[t];
  return score;
}

std::vector<Box3> ReadLcasLabels(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(path + ": cannot open label file");
  std::vector<Box3> boxes;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    std::string category;
    float v[10];
    fields >> category;
    for (float& x : v) fields >> x;
    if (!fields) {
      throw InvalidInput(path + ":" + std::to_string(line_number) +
                         ": expected 'category cx cy cz minx miny minz maxx maxy maxz visibility'");
    }
    if (category != "pedestrian") continue;
    Box3 box;
    box.min = {v[3], v[4], v[5]};
    box.max = {v[6], v[7], v[8]};
    boxes.push_back(box);
  }
  return boxes;
}

std::map<std::string, std::vector<Box3>> ReadBoxCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(path + ": cannot open box file");
  std::map<std::string, std::vector<Box3>> frames;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#' || line.rfind("frame,", 0) == 0) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::string frame;
    Box3 box;
    fields >> frame >> box.min.x() >> box.min.y() >> box.min.z() >> box.max.x() >> box.max.y() >>
        box.max.z();
    if (!fields) {
      throw InvalidInput(path + ":" + std::to_string(line_number) +
                         ": expected frame,min_x,min_y,min_z,max_x,max_y,max_z");
    }
    frames[frame].push_back(box);
  }
  return frames;
}

}  // namespace cleanmap::perception

#include "sim/detector_eval.h"

#include <algorithm>
#include <cmath>

#include "geometry/frames.h"
#include "geometry/pose.h"
#include "perception/lidar/cloud_io.h"
#include "sim/people_eval.h"

namespace cleanmap::sim {
namespace {

double Ratio(int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; }

// Where each visible truth piece is at time t, if it spans t.
std::vector<Eigen::Vector2d> TruthAt(const std::vector<maps::Track>& pieces, double t) {
  std::vector<Eigen::Vector2d> at;
  for (const maps::Track& piece : pieces) {
    const auto& p = piece.points;
    if (p.empty() || t < p.front().t || t > p.back().t) continue;
    const auto b = std::lower_bound(p.begin(), p.end(), t,
                                    [](const maps::TrackPoint& q, double v) { return q.t < v; });
    const auto a = b == p.begin() ? b : b - 1;
    const double f = b->t > a->t ? (t - a->t) / (b->t - a->t) : 0.0;
    at.emplace_back(a->x + f * (b->x - a->x), a->y + f * (b->y - a->y));
  }
  return at;
}

// 0, 1 or 2: the person's bearing from the sensor's nearest axis in 15 degree steps.
int BearingBin(const Eigen::Vector3d& in_sensor) {
  const double deg = std::abs(std::atan2(in_sensor.y(), in_sensor.x())) * 180.0 / M_PI;
  const double from_axis = std::fmod(deg, 90.0);
  return std::min(2, static_cast<int>(std::min(from_axis, 90.0 - from_axis) / 15.0));
}

void ScoreFrame(const std::vector<Eigen::Vector2d>& people,
                const std::vector<perception::HumanCandidate>& found,
                const Eigen::Isometry3d& map_from_sensor, const DetectorEvalConfig& config,
                DetectorEval& e) {
  std::vector<Eigen::Vector2d> centres;
  for (const auto& c : found) {
    const Eigen::Vector3d m = map_from_sensor * c.centroid.cast<double>();
    centres.emplace_back(m.x(), m.y());
  }
  const Eigen::Vector2d sensor = map_from_sensor.translation().head<2>();
  std::vector<bool> on_someone(found.size(), false);
  for (const Eigen::Vector2d& person : people) {
    if ((person - sensor).norm() > config.range_m) continue;
    const int bin =
        BearingBin(map_from_sensor.inverse() * Eigen::Vector3d(person.x(), person.y(), 0.0));
    ++e.visible;
    ++e.visible_by_bearing[static_cast<size_t>(bin)];
    bool candidate = false, detected = false;
    for (size_t c = 0; c < found.size(); ++c) {
      if ((centres[c] - person).norm() > config.match_m) continue;
      on_someone[c] = true;
      candidate = true;
      detected = detected || found[c].is_person;
    }
    e.with_candidate += candidate ? 1 : 0;
    e.candidate_by_bearing[static_cast<size_t>(bin)] += candidate ? 1 : 0;
    e.detected += detected ? 1 : 0;
  }
  for (size_t c = 0; c < found.size(); ++c) {
    if ((centres[c] - sensor).norm() > config.range_m) continue;
    ++e.candidates;
    if (on_someone[c]) continue;
    ++e.candidates_on_nobody;
    e.false_detections += found[c].is_person ? 1 : 0;
  }
}

}  // namespace

double DetectorEval::candidate_recall() const { return Ratio(with_candidate, visible); }
double DetectorEval::precision() const {
  return detected + false_detections > 0
             ? static_cast<double>(detected) / (detected + false_detections)
             : 0.0;
}
double DetectorEval::recall() const { return Ratio(detected, visible); }
double DetectorEval::f1() const {
  const double p = precision(), r = recall();
  return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
}

void DetectorEval::Add(const DetectorEval& o) {
  frames += o.frames;
  visible += o.visible;
  with_candidate += o.with_candidate;
  detected += o.detected;
  candidates += o.candidates;
  candidates_on_nobody += o.candidates_on_nobody;
  false_detections += o.false_detections;
  for (size_t b = 0; b < 3; ++b) {
    visible_by_bearing[b] += o.visible_by_bearing[b];
    candidate_by_bearing[b] += o.candidate_by_bearing[b];
  }
}

DetectorEval EvaluateLidarDetector(const missionlog::MissionLog& log,
                                   const perception::HumanDetector& detector,
                                   const DetectorEvalConfig& config) {
  const std::vector<maps::Track> truth = VisibleTruth(log, config.range_m);
  const auto sensor_height = static_cast<float>(log.info.lidar_mount.translation.z());
  DetectorEval e;
  for (size_t f = 0; f < log.lidar.size(); f += static_cast<size_t>(std::max(1, config.every))) {
    const double t = log.lidar[f].t;
    const geometry::Pose2D pose = geometry::PoseAt(log.poses, t);
    const Eigen::Isometry3d map_from_sensor = geometry::MapFromSensor(pose, log.info.lidar_mount);
    const auto cloud = perception::ReadCloudFile((log.dir / "lidar" / log.lidar[f].file).string());
    ScoreFrame(TruthAt(truth, t), detector.Candidates(cloud, sensor_height), map_from_sensor,
               config, e);
    ++e.frames;
  }
  return e;
}

}  // namespace cleanmap::sim

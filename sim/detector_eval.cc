#include "sim/detector_eval.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/frames.h"
#include "geometry/pose.h"
#include "perception/lidar/cloud_io.h"
#include "sim/people_eval.h"

namespace cleanmap::sim {
namespace {

double Ratio(int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; }

struct PersonAt {
  std::string id;  // the person's, without the piece
  Eigen::Vector2d at;
};

// Where each visible truth piece is at time t, if it spans t.
std::vector<PersonAt> TruthAt(const std::vector<maps::Track>& pieces, double t) {
  std::vector<PersonAt> at;
  for (const maps::Track& piece : pieces) {
    const auto& p = piece.points;
    if (p.empty() || t < p.front().t || t > p.back().t) continue;
    const auto b = std::lower_bound(p.begin(), p.end(), t,
                                    [](const maps::TrackPoint& q, double v) { return q.t < v; });
    const auto a = b == p.begin() ? b : b - 1;
    const double f = b->t > a->t ? (t - a->t) / (b->t - a->t) : 0.0;
    at.push_back({piece.id.substr(0, piece.id.find('#')),
                  {a->x + f * (b->x - a->x), a->y + f * (b->y - a->y)}});
  }
  return at;
}

// 0, 1 or 2: the person's bearing from the sensor's nearest axis in 15 degree steps.
int BearingBin(const Eigen::Vector3d& in_sensor) {
  const double deg = std::abs(std::atan2(in_sensor.y(), in_sensor.x())) * 180.0 / M_PI;
  const double from_axis = std::fmod(deg, 90.0);
  return std::min(2, static_cast<int>(std::min(from_axis, 90.0 - from_axis) / 15.0));
}

// The frame's returns above the ground (`above`) within the footprint of the person at `at`
// (sensor frame); 0 unless they span enough height to show a person.
int ReturnsOn(const perception::LidarCloud& cloud, const perception::ClusterIndices& above,
              const Eigen::Vector3d& at, const DetectorEvalConfig& config) {
  int returns = 0;
  float low = 1e9f, high = -1e9f;
  const double r2 = config.footprint_m * config.footprint_m;
  for (int k : above) {
    const perception::LidarPoint& p = cloud[static_cast<size_t>(k)];
    const double dx = p.x - at.x(), dy = p.y - at.y();
    if (dx * dx + dy * dy > r2) continue;
    ++returns;
    low = std::min(low, p.z);
    high = std::max(high, p.z);
  }
  return high - low >= config.min_extent_m ? returns : 0;
}

double NearestTo(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& others) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& o : others) {
    if (o != p) nearest = std::min(nearest, (o - p).norm());
  }
  return nearest;
}

struct Frame {
  const perception::LidarCloud& cloud;
  perception::ClusterIndices above;  // returns above the ground
  std::vector<perception::HumanCandidate> found;
  Eigen::Isometry3d map_from_sensor;
};

void ScoreFrame(double t, const std::vector<PersonAt>& truth, const Frame& frame,
                const DetectorEvalConfig& config, DetectorEval& e) {
  std::vector<Eigen::Vector2d> people;
  for (const PersonAt& p : truth) people.push_back(p.at);
  const auto& found = frame.found;
  const Eigen::Isometry3d& map_from_sensor = frame.map_from_sensor;
  std::vector<Eigen::Vector2d> centres;
  for (const auto& c : found) {
    const Eigen::Vector3d m = map_from_sensor * c.centroid.cast<double>();
    centres.emplace_back(m.x(), m.y());
  }
  const Eigen::Vector2d sensor = map_from_sensor.translation().head<2>();
  std::vector<bool> on_someone(found.size(), false);
  const Eigen::Isometry3d sensor_from_map = map_from_sensor.inverse();
  for (size_t i = 0; i < people.size(); ++i) {
    const Eigen::Vector2d& person = people[i];
    const double range = (person - sensor).norm();
    if (range > config.range_m || range < config.min_range_m) continue;
    const Eigen::Vector3d in_sensor = sensor_from_map * Eigen::Vector3d(person.x(), person.y(), 0);
    const int bin = BearingBin(in_sensor);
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
    const int returns = ReturnsOn(frame.cloud, frame.above, in_sensor, config);
    if (returns >= config.min_returns) {
      ++e.observable;
      e.observable_with_candidate += candidate ? 1 : 0;
      e.observable_detected += detected ? 1 : 0;
      if (!candidate) {
        e.misses.push_back({t, truth[i].id, person.x(), person.y(), range, returns,
                            NearestTo(person, people), NearestTo(person, centres)});
      }
    }
  }
  for (size_t c = 0; c < found.size(); ++c) {
    const double range = (centres[c] - sensor).norm();
    if (range > config.range_m || range < config.min_range_m) continue;
    ++e.candidates;
    if (on_someone[c]) continue;
    ++e.candidates_on_nobody;
    e.false_detections += found[c].is_person ? 1 : 0;
  }
}

}  // namespace

double DetectorEval::candidate_recall() const { return Ratio(with_candidate, visible); }
double DetectorEval::observable_candidate_recall() const {
  return Ratio(observable_with_candidate, observable);
}
double DetectorEval::observable_recall() const { return Ratio(observable_detected, observable); }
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
  observable += o.observable;
  observable_with_candidate += o.observable_with_candidate;
  observable_detected += o.observable_detected;
  candidates += o.candidates;
  candidates_on_nobody += o.candidates_on_nobody;
  false_detections += o.false_detections;
  for (size_t b = 0; b < 3; ++b) {
    visible_by_bearing[b] += o.visible_by_bearing[b];
    candidate_by_bearing[b] += o.candidate_by_bearing[b];
  }
  misses.insert(misses.end(), o.misses.begin(), o.misses.end());
}

DetectorEval EvaluateLidarDetector(const missionlog::MissionLog& log,
                                   const perception::HumanDetector& detector,
                                   const DetectorEvalConfig& config,
                                   const perception::IsStructure& is_structure) {
  const std::vector<maps::Track> truth = VisibleTruth(log, config.range_m);
  const auto sensor_height = static_cast<float>(log.info.lidar_mount.translation.z());
  DetectorEval e;
  for (size_t f = 0; f < log.lidar.size(); f += static_cast<size_t>(std::max(1, config.every))) {
    const double t = log.lidar[f].t;
    const geometry::Pose2D pose = geometry::PoseAt(log.poses, t);
    const auto cloud = perception::ReadCloudFile((log.dir / "lidar" / log.lidar[f].file).string());
    const Eigen::Isometry3d map_from_sensor = geometry::MapFromSensor(pose, log.info.lidar_mount);
    const perception::HumanDetectorConfig& d = detector.config();
    const auto candidates =
        is_structure
            ? detector.Candidates(
                  perception::WithoutStructure(cloud, map_from_sensor, is_structure), sensor_height)
            : detector.Candidates(cloud, sensor_height);
    const Frame frame{cloud,
                      perception::PointsAboveGround(cloud, sensor_height, d.clustering.z_min,
                                                    d.clustering.z_max, d.ground),
                      candidates, map_from_sensor};
    ScoreFrame(t, TruthAt(truth, t), frame, config, e);
    ++e.frames;
  }
  return e;
}

maps::StructureGrid MappedStructure(const missionlog::MissionLog& log,
                                    const maps::StaticMapConfig& map, int every,
                                    double min_extent_m, double max_free_share) {
  maps::OccupancyBuilder builder(map);
  for (size_t f = 0; f < log.lidar.size(); f += static_cast<size_t>(std::max(1, every))) {
    const geometry::Pose2D pose = geometry::PoseAt(log.poses, log.lidar[f].t);
    const auto cloud = perception::ReadCloudFile((log.dir / "lidar" / log.lidar[f].file).string());
    const Eigen::Isometry3d map_from_sensor = geometry::MapFromSensor(pose, log.info.lidar_mount);
    builder.AddScan(perception::StaticMapPoints(cloud, map_from_sensor),
                    map_from_sensor.translation());
  }
  return builder.Structure(min_extent_m, max_free_share);
}

}  // namespace cleanmap::sim

#include "sim/rgbd_eval.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"
#include "geometry/frames.h"
#include "perception/floor/image_io.h"
#include "sim/people_eval.h"

namespace cleanmap::sim {
namespace {

double Wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// Where the visible people were at `t`: linear between the two truth samples around it.
std::vector<geometry::Position> PeopleAt(const std::vector<maps::Track>& truth, double t) {
  std::vector<geometry::Position> out;
  for (const maps::Track& track : truth) {
    const auto& p = track.points;
    if (p.empty() || t < p.front().t || t > p.back().t) continue;
    const auto next = std::lower_bound(p.begin(), p.end(), t,
                                       [](const maps::TrackPoint& q, double s) { return q.t < s; });
    if (next == p.begin()) {
      out.push_back({next->x, next->y});
      continue;
    }
    const auto prev = next - 1;
    const double w = next->t > prev->t ? (t - prev->t) / (next->t - prev->t) : 0.0;
    out.push_back({prev->x + w * (next->x - prev->x), prev->y + w * (next->y - prev->y)});
  }
  return out;
}

struct Polar {
  double range = 0, bearing = 0;
};

Polar PolarFrom(double sx, double sy, double syaw, double x, double y) {
  return {std::hypot(x - sx, y - sy), Wrap(std::atan2(y - sy, x - sx) - syaw)};
}

// One frame's detections of one detector against the people at that time.
void ScoreFrame(const std::vector<maps::Detection>& detections,
                const std::vector<geometry::Position>& people, const Eigen::Isometry3d& camera,
                const RgbdEvalConfig& config, RgbdDetectorEval* e) {
  const Eigen::Vector3d axis = camera.linear().col(0);
  const double cx = camera.translation().x(), cy = camera.translation().y();
  const double cyaw = std::atan2(axis.y(), axis.x());
  for (const geometry::Position& p : people) {
    const Polar truth = PolarFrom(cx, cy, cyaw, p.x, p.y);
    if (truth.range < config.min_range_m || truth.range > config.max_range_m ||
        std::abs(truth.bearing) > config.half_fov_rad) {
      continue;
    }
    ++e->in_view;
    e->found += std::any_of(detections.begin(), detections.end(), [&](const maps::Detection& d) {
      return std::hypot(d.x - p.x, d.y - p.y) <= config.match_m;
    });
  }
  for (const maps::Detection& d : detections) {
    ++e->detections;
    const geometry::Position* nearest = nullptr;
    double best = config.match_m;
    for (const geometry::Position& p : people) {
      const double distance = std::hypot(d.x - p.x, d.y - p.y);
      if (distance <= best) best = distance, nearest = &p;
    }
    if (!nearest) continue;
    ++e->on_people;
    const Polar seen = PolarFrom(d.sensor_x, d.sensor_y, d.sensor_yaw, d.x, d.y);
    const Polar truth = PolarFrom(d.sensor_x, d.sensor_y, d.sensor_yaw, nearest->x, nearest->y);
    const double dr = seen.range - truth.range, db = Wrap(seen.bearing - truth.bearing);
    e->range_sum += dr;
    e->range_sq += dr * dr;
    e->bearing_sum += db;
    e->bearing_sq += db * db;
  }
}

double Std(double sum, double sq, int n) {
  if (n < 2) return 0.0;
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sq / n - mean * mean));
}

}  // namespace

double RgbdDetectorEval::precision() const {
  return detections ? static_cast<double>(on_people) / detections : 0.0;
}
double RgbdDetectorEval::recall() const {
  return in_view ? static_cast<double>(found) / in_view : 0.0;
}
double RgbdDetectorEval::range_bias() const { return on_people ? range_sum / on_people : 0.0; }
double RgbdDetectorEval::range_std() const { return Std(range_sum, range_sq, on_people); }
double RgbdDetectorEval::bearing_bias() const { return on_people ? bearing_sum / on_people : 0.0; }
double RgbdDetectorEval::bearing_std() const { return Std(bearing_sum, bearing_sq, on_people); }

void RgbdDetectorEval::Add(const RgbdDetectorEval& o) {
  detections += o.detections;
  on_people += o.on_people;
  in_view += o.in_view;
  found += o.found;
  range_sum += o.range_sum;
  range_sq += o.range_sq;
  bearing_sum += o.bearing_sum;
  bearing_sq += o.bearing_sq;
}

std::map<std::string, RgbdDetectorEval> EvaluateRgbdDetectors(const missionlog::MissionLog& log,
                                                              const RgbdPerceive& perceive,
                                                              const RgbdEvalConfig& config) {
  if (log.rgbd.empty() || !log.info.rgbd_mount) {
    throw InvalidInput(log.dir.string() + ": no forward-camera frames to score");
  }
  // People behind a wall or shelf are no one the camera could see; farther than max_range_m too,
  // so that detections beyond it (to the depth's 7 m) still find whom they are on.
  const std::vector<maps::Track> truth = VisibleTruth(log, std::max(12.0, config.max_range_m + 2));
  std::map<std::string, RgbdDetectorEval> out;
  for (size_t k = 0; k < log.rgbd.size(); k += static_cast<size_t>(std::max(1, config.every))) {
    const missionlog::RgbdFrameRef& ref = log.rgbd[k];
    const geometry::Pose2D robot = geometry::PoseAt(log.poses, ref.t);
    const auto path = missionlog::FramePath(log, "rgbd", ref.depth);
    const perception::RgbdFrame frame{
        perception::DecodeDepth(perception::ReadFileBytes(path), path),
        {},
        log.info.rgbd_intrinsics};
    const auto camera = geometry::MapFromSensor(robot, *log.info.rgbd_mount);
    const auto people = PeopleAt(truth, ref.t);
    for (const auto& [name, detections] : perceive(ref.t, robot, frame)) {
      ScoreFrame(detections, people, camera, config, &out[name]);
    }
  }
  return out;
}

}  // namespace cleanmap::sim

#include "perception/tracking/trajectory_labels.h"

#include <cmath>

#include "common/errors.h"

namespace cleanmap::perception {

TrajectoryMotion MeasureMotion(const std::vector<TrackPointEstimate>& points, double path_step_s) {
  TrajectoryMotion m;
  if (points.empty()) return m;
  m.duration = points.back().t - points.front().t;
  double speed = 0, variance = 0;
  for (const auto& p : points) {
    speed += std::hypot(p.vx, p.vy);
    variance += p.variance;
  }
  m.mean_speed = speed / static_cast<double>(points.size());
  m.mean_variance = variance / static_cast<double>(points.size());
  // Average the positions over consecutive steps of path_step_s, then sum the distances.
  double sx = 0, sy = 0, start = points.front().t;
  int n = 0;
  bool have_previous = false;
  double px = 0, py = 0;
  const auto close_step = [&] {
    const double x = sx / n, y = sy / n;
    if (have_previous) m.path += std::hypot(x - px, y - py);
    px = x, py = y, have_previous = true;
    sx = sy = 0, n = 0;
  };
  for (const auto& p : points) {
    if (n > 0 && p.t - start >= path_step_s) {
      close_step();
      start = p.t;
    }
    sx += p.x, sy += p.y, ++n;
  }
  if (n > 0) close_step();
  return m;
}

TrajectoryLabel LabelTrajectory(const std::vector<TrackPointEstimate>& points,
                                const TrajectoryLabelConfig& c) {
  if (points.size() < 2) return TrajectoryLabel::kUnknown;
  const TrajectoryMotion m = MeasureMotion(points, c.path_step_s);
  if (m.path >= c.human_min_path && m.mean_speed >= c.human_min_speed &&
      m.mean_speed <= c.human_max_speed) {
    return TrajectoryLabel::kHuman;
  }
  if (m.path <= c.static_max_path && m.mean_speed <= c.static_max_speed &&
      m.mean_variance <= c.static_max_variance) {
    return TrajectoryLabel::kStatic;
  }
  return TrajectoryLabel::kUnknown;
}

void ValidateTrajectoryLabelConfig(const TrajectoryLabelConfig& c) {
  for (double v : {c.human_min_path, c.human_min_speed, c.human_max_speed, c.static_max_path,
                   c.static_max_speed, c.static_max_variance, c.path_step_s}) {
    if (!(v >= 0) || !std::isfinite(v)) {
      throw InvalidInput("trajectory label thresholds must be finite and >= 0");
    }
  }
  if (c.human_min_speed > c.human_max_speed) {
    throw InvalidInput("human_min_speed must not exceed human_max_speed");
  }
  if (c.static_max_path >= c.human_min_path) {
    throw InvalidInput("static_max_path must be below human_min_path");
  }
}

}  // namespace cleanmap::perception

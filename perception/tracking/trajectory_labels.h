// Labels a tracked trajectory by how it moved, the rule of the FLOBOT online-learning framework:
// a track that walked far enough at a walking pace was a person; one that barely moved, slowly
// and with a confident filter, was a static object. Everything else stays unlabelled. The
// clusters behind a labelled trajectory become training samples for the lidar classifier.
#pragma once

#include <vector>

#include "perception/tracking/people_tracker.h"

namespace cleanmap::perception {

struct TrajectoryLabelConfig {
  double human_min_path = 3.0;        // m travelled, at least
  double human_min_speed = 0.3;       // m/s, mean speed within...
  double human_max_speed = 1.0;       // ...this range
  double static_max_path = 0.2;       // m travelled, at most
  double static_max_speed = 0.2;      // m/s mean speed, at most
  double static_max_variance = 0.02;  // m^2, mean var(x) + var(y) of the filter, at most
  // The path is measured on the trajectory averaged over steps of this length, so that filter
  // jitter of a standing object does not add up to a walk (the reference summed raw steps).
  double path_step_s = 2.0;
};

enum class TrajectoryLabel { kUnknown, kHuman, kStatic };

struct TrajectoryMotion {
  double duration = 0;       // s
  double path = 0;           // m, on the averaged trajectory
  double mean_speed = 0;     // m/s, mean |v| of the filter's velocity
  double mean_variance = 0;  // m^2
};

TrajectoryMotion MeasureMotion(const std::vector<TrackPointEstimate>& points, double path_step_s);
TrajectoryLabel LabelTrajectory(const std::vector<TrackPointEstimate>& points,
                                const TrajectoryLabelConfig& config);
// Throws InvalidInput for negative or non-finite thresholds, or min > max.
void ValidateTrajectoryLabelConfig(const TrajectoryLabelConfig& config);

}  // namespace cleanmap::perception

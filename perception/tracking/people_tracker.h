// A multi-target tracker for people fed by any number of detectors (the reference's Bayesian
// tracker re-built): per-detector observation model and noise, Mahalanobis gating with a chi^2
// gate, nearest-neighbour or NNJPDA association, track creation from `seq_size` detections
// within `seq_time`, and deletion when the position uncertainty grows past `std_limit`.
//
// Robustness the reference lacked: dt = 0 and duplicate detections are harmless; detections that
// arrive late (older than the tracker's clock) are applied at the current time instead of
// rewinding; association work is polynomial, so 50 people do not stall it.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "perception/tracking/track_filters.h"

namespace cleanmap::perception {

enum class Association { kNearestNeighbour, kNnJpda };

struct DetectorModel {
  std::string name;
  ObservationModel model = ObservationModel::kCartesian;
  Eigen::Vector2d noise_std{0.1, 0.1};  // cartesian: m, m; polar: m, rad
  Association association = Association::kNearestNeighbour;
  int seq_size = 3;       // detections that start a track...
  double seq_time = 1.0;  // ...if they fall within this many seconds
};

struct TrackerConfig {
  FilterKind filter = FilterKind::kUkf;
  MotionConfig motion;
  double gate_probability = 0.01;      // chi^2 gate: P(a true detection falls outside) = 0.01
  double std_limit = 1.0;              // drop a track when var(x) + var(y) > std_limit^2 (m)
  double initial_velocity_std = 1.0;   // m/s, for a new track's velocity
  double max_initiation_speed = 2.5;   // m/s: detections of one new person cannot be further apart
  double detection_probability = 0.9;  // NNJPDA: P(a person is detected in a frame)
  double clutter_density = 0.05;       // NNJPDA: false detections per square metre
  int particles = 300;                 // particle filter only
  std::vector<DetectorModel> detectors = {DetectorModel{"default"}};
};

// The filter's estimate right after one associated detection.
struct TrackPointEstimate {
  double t = 0;
  double x = 0, y = 0;
  double vx = 0, vy = 0;
  double variance = 0;  // var(x) + var(y), m^2
  int64_t tag = -1;     // the caller's tag of the detection (Process), -1 if none
};

struct LiveTrack {
  int id = 0;
  TrackState state = TrackState::Zero();
  TrackCovariance covariance = TrackCovariance::Identity();
  double last_update = 0.0;
  int updates = 0;
};

struct FinishedTrack {
  int id = 0;
  std::vector<TrackPointEstimate> points;  // the estimate after each update
};

class PeopleTracker {
 public:
  // Throws InvalidInput for an invalid configuration.
  explicit PeopleTracker(const TrackerConfig& config);
  ~PeopleTracker();

  // One frame of one detector at time t. Polar detections need the sensor pose (x, y, yaw).
  // Throws InvalidInput for an unknown detector or non-finite values.
  // `tags`, if not empty, holds one caller-chosen tag per detection; each trajectory point
  // carries the tag of the detection it was updated with (e.g. to find a cluster again).
  void Process(const std::string& detector, double t, const std::vector<Eigen::Vector2d>& z,
               const Eigen::Vector3d& sensor_pose = Eigen::Vector3d::Zero(),
               std::span<const int64_t> tags = {});

  std::vector<LiveTrack> live_tracks() const;
  // Tracks dropped since the last call (and, with `all`, the live ones too, as at a mission end).
  std::vector<FinishedTrack> TakeFinished(bool all = false);
  // The history of each live track that spans at least `min_span` seconds, moved out of the
  // track (which keeps running): lets a caller look at long-lived tracks piece by piece.
  std::vector<FinishedTrack> TakeHistory(double min_span);
  double time() const { return time_; }

 private:
  struct Track;
  struct Candidate;
  void Predict(double t);
  void Drop(bool all);
  // The track index associated with each detection, or -1.
  std::vector<int> AssociateNearest(const std::vector<std::vector<double>>& d2,
                                    size_t detections) const;
  std::vector<int> AssociateNnJpda(const std::vector<std::vector<double>>& d2,
                                   const std::vector<std::vector<double>>& likelihood,
                                   size_t detections) const;
  void Initiate(const DetectorModel& model, double t,
                const std::vector<std::pair<Eigen::Vector2d, int64_t>>& positions);

  TrackerConfig config_;
  double gate_ = 0;  // chi^2 threshold, 2 degrees of freedom
  double time_ = -1e300;
  int next_id_ = 1;
  std::vector<std::unique_ptr<Track>> tracks_;
  std::map<std::string, std::vector<Candidate>> candidates_;
  std::vector<FinishedTrack> finished_;
};

}  // namespace cleanmap::perception

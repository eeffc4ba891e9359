#include "pipeline/mission_tracking.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace cleanmap::pipeline {

perception::TrackerConfig MissionTrackingConfig::DefaultTrackerConfig() {
  perception::TrackerConfig c;
  c.detectors.clear();
  perception::DetectorModel lidar{"lidar"};
  lidar.noise_std = {0.1, 0.1};
  lidar.association = perception::Association::kNnJpda;
  lidar.seq_size = 3;
  lidar.seq_time = 1.0;
  perception::DetectorModel legs{"legs"};
  legs.model = perception::ObservationModel::kPolar;
  legs.noise_std = {0.1, 0.05};  // m, rad
  legs.seq_size = 4;
  legs.seq_time = 1.0;
  // The forward camera, polar: bearing from the image, range from depth (moved from the front of
  // the body to its centre, perception::RgbdPeopleConfig). bench/rgbd_calibration.sh measured
  // the spreads against the simulator's truth (training seeds): upper bodies 0.044 m and
  // 0.018 rad, leg pairs 0.23 m and 0.075 rad (a pair is now and then one leg each of two people
  // walking together). An upper body's noise is about twice its spread: the head sways about the
  // body's centre, which the lidar's cluster follows, and with the spread alone one person seen
  // by both made two tracks more often (on training seeds airport 33 and supermarket 11, 2 and 4
  // more ID switches). At 5 Hz, a track starts from a second of the camera's detections.
  perception::DetectorModel upper_body{"upper_body"};
  upper_body.model = perception::ObservationModel::kPolar;
  upper_body.noise_std = {0.1, 0.03};
  upper_body.seq_size = 5;
  upper_body.seq_time = 1.5;
  perception::DetectorModel rgbd_legs{"rgbd_legs"};
  rgbd_legs.model = perception::ObservationModel::kPolar;
  rgbd_legs.noise_std = {0.23, 0.08};
  rgbd_legs.seq_size = 6;
  rgbd_legs.seq_time = 1.5;
  c.detectors = {lidar, legs, upper_body, rgbd_legs};
  return c;
}

void ValidateMissionTrackingConfig(const MissionTrackingConfig& c) {
  perception::PeopleTracker probe(c.tracker);  // throws for an invalid tracker configuration
  perception::ReorderBuffer reorder(c.reorder);
  std::vector<std::string> names;
  for (const auto& d : c.tracker.detectors) {
    if (d.name.empty() || d.name.size() > 64) {
      throw InvalidInput("tracker detector names must be 1..64 characters");
    }
    names.push_back(d.name);
  }
  std::sort(names.begin(), names.end());
  if (std::adjacent_find(names.begin(), names.end()) != names.end()) {
    throw InvalidInput("tracker detector names must be unique");
  }
  if (c.max_live_missions < 1) throw InvalidInput("tracker max_live_missions must be >= 1");
  if (c.min_track_points < 2) throw InvalidInput("tracker min_track_points must be >= 2");
  const auto& s = c.stitching;
  if (!(s.max_gap_s >= 0 && s.max_gap_s <= 60 && s.base_radius_m > 0 && s.base_radius_m <= 10 &&
        s.radius_per_s >= 0 && s.radius_per_s <= 10)) {
    throw InvalidInput(
        "tracker stitching needs stitch_max_gap_s in [0, 60] s, stitch_radius_m in (0, 10] m and "
        "stitch_radius_per_s in [0, 10] m/s");
  }
  const auto& d = c.duplicates;
  if (!(d.radius_m > 0 && d.radius_m <= 2 && d.min_share > 0 && d.min_share <= 1)) {
    throw InvalidInput(
        "tracker duplicates needs duplicate_radius_m in (0, 2] m and duplicate_share in (0, 1]");
  }
  const auto& r = c.reidentification;
  if (!(r.max_gap_s >= 0 && r.max_gap_s <= 86400) || !(r.gate >= 0 && r.gate <= 10)) {
    throw InvalidInput(
        "tracker re-identification needs reid_max_gap_s in [0, 86400] s and "
        "reid_gate in [0, 10]");
  }
  const auto& f = c.structure;
  if (!(f.radius_m >= 0 && f.radius_m <= 1) || !(f.min_extent_m >= 0 && f.min_extent_m <= 100) ||
      !(f.max_free_share >= 0 && f.max_free_share <= 100)) {
    throw InvalidInput(
        "tracker structure filter needs structure_radius_m in [0, 1] m, "
        "structure_min_extent_m in [0, 100] m and structure_max_free_share in [0, 100]");
  }
}

std::vector<perception::DetectionFrame> FramesOf(const perception::DetectorModel& model,
                                                 std::span<const maps::Detection> detections,
                                                 std::vector<perception::Look>* looks) {
  const bool polar = model.model == perception::ObservationModel::kPolar;
  // Key: time and, for polar detectors, the sensor pose the frame was measured from.
  std::map<std::tuple<double, double, double, double>, perception::DetectionFrame> frames;
  for (const maps::Detection& d : detections) {
    const auto key = polar ? std::make_tuple(d.t, d.sensor_x, d.sensor_y, d.sensor_yaw)
                           : std::make_tuple(d.t, 0.0, 0.0, 0.0);
    auto& frame = frames[key];
    frame.detector = model.name;
    frame.t = d.t;
    if (polar) {
      frame.sensor_pose = {d.sensor_x, d.sensor_y, d.sensor_yaw};
      const double dx = d.x - d.sensor_x, dy = d.y - d.sensor_y;
      frame.z.emplace_back(std::hypot(dx, dy),
                           std::remainder(std::atan2(dy, dx) - d.sensor_yaw, 2 * M_PI));
    } else {
      frame.z.emplace_back(d.x, d.y);
    }
    if (looks != nullptr) {  // each detection tagged with where its look is
      frame.tags.push_back(static_cast<int64_t>(looks->size()));
      looks->push_back({d.height, d.legs_reflectivity, d.torso_reflectivity});
    }
  }
  std::vector<perception::DetectionFrame> out;
  out.reserve(frames.size());
  for (auto& [key, frame] : frames) out.push_back(std::move(frame));
  return out;
}

namespace {

const perception::DetectorModel* FindDetector(const perception::TrackerConfig& c,
                                              const std::string& name) {
  for (const auto& d : c.detectors) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

// The frames of every configured detector, in time order (detectors no longer configured are
// skipped: their detections were stored before the configuration changed).
std::vector<perception::DetectionFrame> TimeOrderedFrames(
    const perception::TrackerConfig& config,
    const std::map<std::string, std::vector<maps::Detection>>& detections,
    std::vector<perception::Look>* looks) {
  std::vector<perception::DetectionFrame> frames;
  for (const auto& [name, list] : detections) {
    const perception::DetectorModel* model = FindDetector(config, name);
    if (model == nullptr) continue;
    for (auto& f : FramesOf(*model, list, looks)) frames.push_back(std::move(f));
  }
  std::stable_sort(frames.begin(), frames.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
  return frames;
}

// The detections but those on the site's fixed structure.
std::map<std::string, std::vector<maps::Detection>> OffStructure(
    const std::map<std::string, std::vector<maps::Detection>>& detections,
    const maps::StructureGrid& structure, const StructureFilterConfig& config) {
  std::map<std::string, std::vector<maps::Detection>> kept;
  for (const auto& [detector, list] : detections) {
    auto& out = kept[detector];
    for (const maps::Detection& d : list) {
      if (!structure.Near(d.x, d.y, config.radius_m)) out.push_back(d);
    }
  }
  return kept;
}

void Apply(perception::PeopleTracker& tracker, const perception::DetectionFrame& f) {
  tracker.Process(f.detector, f.t, f.z, f.sensor_pose, f.tags);
}

// Each piece's appearance, from the looks of the detections it was updated with.
std::vector<perception::PieceAppearance> AppearanceOf(
    const std::vector<perception::FinishedTrack>& pieces,
    const std::vector<perception::Look>& looks) {
  std::vector<perception::PieceAppearance> out;
  out.reserve(pieces.size());
  std::vector<perception::Look> seen;
  for (const perception::FinishedTrack& piece : pieces) {
    seen.clear();
    for (const auto& p : piece.points) {
      if (p.tag >= 0 && static_cast<size_t>(p.tag) < looks.size()) {
        seen.push_back(looks[static_cast<size_t>(p.tag)]);
      }
    }
    out.push_back(perception::SummariseLooks(seen));
  }
  return out;
}

}  // namespace

struct MissionTracking::LiveMission {
  explicit LiveMission(const MissionTrackingConfig& c) : reorder(c.reorder), tracker(c.tracker) {}
  std::mutex mutex;
  perception::ReorderBuffer reorder;
  perception::PeopleTracker tracker;
  maps::StructureGrid structure;  // empty: nothing is left out
};

MissionTracking::MissionTracking(MissionWriter& writer, const MissionTrackingConfig& config)
    : writer_(writer), config_(config) {
  ValidateMissionTrackingConfig(config);
}

MissionTracking::~MissionTracking() = default;

void MissionTracking::Validate(const std::string& detector,
                               std::span<const maps::Detection> detections) const {
  const perception::DetectorModel* model = FindDetector(config_.tracker, detector);
  if (model == nullptr) {
    std::string names;
    for (const auto& d : config_.tracker.detectors) names += (names.empty() ? "" : ", ") + d.name;
    throw InvalidInput("unknown detector '" + detector +
                       "'; the tracker is configured for: " + names);
  }
  if (model->model != perception::ObservationModel::kPolar) return;
  for (size_t k = 0; k < detections.size(); ++k) {
    if (!detections[k].has_sensor()) {
      throw InvalidInput("detection " + std::to_string(k) + ": detector '" + detector +
                         "' measures range and bearing, so each detection needs the sensor pose");
    }
  }
}

std::map<std::string, std::vector<maps::Detection>> MissionTracking::StoredDetections(
    const std::string& mission_id) {
  return writer_.ReadDetections(mission_id);
}

std::shared_ptr<MissionTracking::LiveMission> MissionTracking::LiveFor(
    const std::string& mission_id, bool* rebuilt) {
  if (rebuilt) *rebuilt = false;
  {
    std::lock_guard lock(mutex_);
    const auto it = live_.find(mission_id);
    if (it != live_.end()) {
      recent_.splice(recent_.begin(), recent_, it->second.second);
      return it->second.first;
    }
  }
  // Rebuilt from what is stored, outside the map's lock (reading can take a while).
  auto live = std::make_shared<LiveMission>(config_);
  if (structure_source_ && config_.structure.enabled) {
    live->structure = structure_source_(mission_id);
  }
  const auto stored =
      OffStructure(StoredDetections(mission_id), live->structure, config_.structure);
  for (const auto& frame : TimeOrderedFrames(config_.tracker, stored, nullptr)) {
    Apply(live->tracker, frame);
  }
  std::lock_guard lock(mutex_);
  const auto it = live_.find(mission_id);
  if (it != live_.end()) return it->second.first;  // another request rebuilt it meanwhile
  recent_.push_front(mission_id);
  live_.emplace(mission_id, std::make_pair(live, recent_.begin()));
  if (rebuilt) *rebuilt = true;
  while (live_.size() > config_.max_live_missions) {
    live_.erase(recent_.back());
    recent_.pop_back();
  }
  return live;
}

void MissionTracking::OnDetections(const std::string& mission_id, const std::string& detector,
                                   std::span<const maps::Detection> detections) {
  const perception::DetectorModel* model = FindDetector(config_.tracker, detector);
  if (model == nullptr || detections.empty()) return;
  bool rebuilt = false;
  const auto live = LiveFor(mission_id, &rebuilt);
  if (rebuilt) return;  // the rebuild read these detections from the store already
  std::lock_guard lock(live->mutex);
  std::vector<maps::Detection> kept;
  for (const maps::Detection& d : detections) {
    if (!live->structure.Near(d.x, d.y, config_.structure.radius_m)) kept.push_back(d);
  }
  for (auto& frame : FramesOf(*model, kept, nullptr)) {
    for (const auto& due : live->reorder.Push(std::move(frame))) Apply(live->tracker, due);
  }
  live->tracker.TakeFinished();  // the kept trajectories come from the stored detections
}

LiveTracksView MissionTracking::Live(const std::string& mission_id) {
  const auto live = LiveFor(mission_id);
  std::lock_guard lock(live->mutex);
  LiveTracksView view;
  view.time = live->tracker.time() < -1e299 ? 0.0 : live->tracker.time();
  view.tracks = live->tracker.live_tracks();
  view.waiting_frames = live->reorder.waiting();
  view.late_frames = live->reorder.late_frames();
  return view;
}

std::vector<maps::Track> MissionTracking::Trajectories(const std::string& mission_id,
                                                       const maps::StructureGrid* structure) {
  return TrackDetections(config_, StoredDetections(mission_id), structure);
}

std::vector<maps::Track> TrackDetections(
    const MissionTrackingConfig& config,
    const std::map<std::string, std::vector<maps::Detection>>& detections,
    const maps::StructureGrid* structure) {
  perception::PeopleTracker tracker(config.tracker);
  std::vector<perception::Look> looks;  // by detection tag
  std::map<std::string, std::vector<maps::Detection>> off_structure;
  const auto* kept = &detections;
  if (structure != nullptr && config.structure.enabled) {
    off_structure = OffStructure(detections, *structure, config.structure);
    kept = &off_structure;
  }
  for (const auto& frame : TimeOrderedFrames(config.tracker, *kept, &looks)) {
    Apply(tracker, frame);
  }
  std::vector<perception::FinishedTrack> pieces =
      perception::StitchTracks(tracker.TakeFinished(true), config.stitching);
  const std::vector<perception::PieceAppearance> appearance = AppearanceOf(pieces, looks);
  std::vector<maps::Track> tracks;
  // Duplicates last: a second track on someone is only seen as such beside their whole track.
  const std::vector<perception::FinishedTrack> people = perception::DropDuplicateTracks(
      perception::JoinReappearances(std::move(pieces), appearance, config.reidentification),
      config.duplicates);
  for (const auto& finished : people) {
    if (static_cast<int>(finished.points.size()) < config.min_track_points) continue;
    maps::Track track{"tracker-" + std::to_string(finished.id), {}};
    for (const auto& p : finished.points) {
      if (!track.points.empty() && p.t <= track.points.back().t) continue;  // one point per time
      track.points.push_back({p.t, p.x, p.y});
    }
    tracks.push_back(std::move(track));
  }
  return tracks;
}

void MissionTracking::Forget(const std::string& mission_id) {
  std::lock_guard lock(mutex_);
  const auto it = live_.find(mission_id);
  if (it == live_.end()) return;
  recent_.erase(it->second.second);
  live_.erase(it);
}

}  // namespace cleanmap::pipeline

// The trajectory pipeline of the server: people detections of every detector, per mission, go
// through a reorder buffer into a live tracker (for GET .../tracks/live); when the mission ends,
// a fresh tracker runs over the mission's stored detections in time order and its trajectories
// go to the map store's human layers.
//
// Why two passes: the live tracker sees detections in arrival order and lives in memory; the
// trajectories that are kept must not depend on either. The stored detections were acknowledged
// only after they were committed, so after a crash the same trajectories come out, and a live
// tracker that is missing (restart, eviction) is rebuilt from the store on demand.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "maps/static_map.h"
#include "mapstore/map_store.h"
#include "perception/tracking/people_tracker.h"
#include "perception/tracking/reidentification.h"
#include "perception/tracking/reorder_buffer.h"
#include "perception/tracking/track_duplicates.h"
#include "perception/tracking/track_stitching.h"
#include "pipeline/mission_writer.h"

namespace cleanmap::pipeline {

// Lidar "people" on the site's fixed structure (maps::StructureGrid): a shelf end's face is a
// person-sized, person-tall cluster that the classifier often takes for one, and a static track
// of it counts as a person met and puts person-seconds on the shelf. Detections whose position
// is within `radius_m` of a structure column are dropped before tracking: a person's centre is at
// least a body's half width from what they stand beside.
struct StructureFilterConfig {
  bool enabled = true;
  double radius_m = 0.12;
  double min_extent_m = 1.2;    // smaller never-seen-through blobs may be people who stayed put
  double max_free_share = 1.0;  // seen free at most this often per time seen occupied
};

struct MissionTrackingConfig {
  perception::TrackerConfig tracker = DefaultTrackerConfig();
  perception::ReorderConfig reorder;
  perception::DuplicateConfig duplicates;  // a person followed twice at once: the shorter dropped
  perception::StitchingConfig stitching;   // pieces of one person's trajectory joined at the end
  perception::ReidentificationConfig reidentification;  // and encounters of one person after
  StructureFilterConfig structure;
  // Live trackers kept in memory (tens of KB each); the least recently fed beyond it is dropped
  // and rebuilt from the store when it is fed again, so this must exceed the missions open at
  // once, or every post rebuilds one.
  size_t max_live_missions = 1024;
  int min_track_points = 5;  // shorter trajectories are not kept (a glimpse is not a walk)

  // The FLOBOT detectors: the 3D lidar (positions, 10 Hz), the 2D-laser leg detector (range and
  // bearing) and the forward RGB-D camera's upper-body and leg detectors (range and bearing).
  static perception::TrackerConfig DefaultTrackerConfig();
};

// Throws InvalidInput naming the problem.
void ValidateMissionTrackingConfig(const MissionTrackingConfig& config);

struct LiveTracksView {
  double time = 0;  // the tracker's clock: the newest detection it has applied
  std::vector<perception::LiveTrack> tracks;
  size_t waiting_frames = 0;  // in the reorder buffer
  int64_t late_frames = 0;
};

class MissionTracking {
 public:
  // The site's fixed structure for a mission, as mapped when its live tracker is made.
  using StructureSource = std::function<maps::StructureGrid(const std::string& mission_id)>;

  // Stored detections are read back through `writer`, where they were written.
  MissionTracking(MissionWriter& writer, const MissionTrackingConfig& config);
  ~MissionTracking();

  // With a source (and config.structure enabled), live trackers leave out the detections on the
  // structure mapped when they were made, as the stored trajectories leave out those on the
  // structure mapped by the mission's end: a shelf end is not followed live as a person either.
  void SetStructureSource(StructureSource source) { structure_source_ = std::move(source); }

  const MissionTrackingConfig& config() const { return config_; }

  // InvalidInput unless `detector` is configured and each detection suits its model (range and
  // bearing detectors need the sensor pose). Call before storing the detections.
  void Validate(const std::string& detector, std::span<const maps::Detection> detections) const;
  // Detections that were committed to the mission: on to its live tracker.
  void OnDetections(const std::string& mission_id, const std::string& detector,
                    std::span<const maps::Detection> detections);
  LiveTracksView Live(const std::string& mission_id);
  // The mission's trajectories from its stored detections (ids "tracker-<n>"), without those on
  // `structure` (if given).
  std::vector<maps::Track> Trajectories(const std::string& mission_id,
                                        const maps::StructureGrid* structure = nullptr);
  // Drops the live tracker (after the mission ended).
  void Forget(const std::string& mission_id);

 private:
  struct LiveMission;
  // `rebuilt` tells whether this call built the tracker from the store.
  std::shared_ptr<LiveMission> LiveFor(const std::string& mission_id, bool* rebuilt = nullptr);
  std::map<std::string, std::vector<maps::Detection>> StoredDetections(
      const std::string& mission_id);

  MissionWriter& writer_;
  MissionTrackingConfig config_;
  StructureSource structure_source_;
  std::mutex mutex_;
  std::list<std::string> recent_;  // most recently used first
  std::map<std::string, std::pair<std::shared_ptr<LiveMission>, std::list<std::string>::iterator>>
      live_;
};

// Trajectories of detections by detector: a fresh tracker over all of them in time order, pieces
// of one walk stitched and encounters of one person joined by their looks, ids "tracker-<n>",
// shorter than min_track_points dropped. Detectors not configured are ignored, and so are
// detections on `structure` (if given and config.structure is enabled).
std::vector<maps::Track> TrackDetections(
    const MissionTrackingConfig& config,
    const std::map<std::string, std::vector<maps::Detection>>& detections,
    const maps::StructureGrid* structure = nullptr);

// Frames of one detector from its detections: one per (time, sensor pose), in the detector
// model's form (positions, or range and bearing from the stored sensor pose). With `looks`, each
// detection is tagged with the index of its look, appended there.
std::vector<perception::DetectionFrame> FramesOf(const perception::DetectorModel& model,
                                                 std::span<const maps::Detection> detections,
                                                 std::vector<perception::Look>* looks = nullptr);

}  // namespace cleanmap::pipeline

// Accumulates trajectories and robot poses into the per-slot human layers:
//   passes            distinct trajectories that entered a cell,
//   person_seconds    time people spent in a cell,
//   observed_seconds  time a cell was inside the robot's sensor footprint.
// A segment between consecutive track samples is rasterised exactly (every cell it crosses gets
// the share of the segment's time proportional to the length inside it), so fast walkers leave no
// gaps; segments and pose intervals that cross a slot boundary are split between the slots.
#pragma once

#include <limits>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "geometry/grid_geometry.h"
#include "maps/mission_data.h"
#include "maps/tiled_layer.h"
#include "maps/time_slots.h"
#include "maps/visibility.h"

namespace cleanmap::maps {

struct HumanLayerConfig {
  double footprint_radius_m = 10.0;   // cells whose centre is within this distance are observed
  double max_track_gap_s = 10.0;      // a longer gap between track samples is not interpolated
  double max_track_speed_mps = 15.0;  // nor is a faster one (a tracker glitch, not a person)
  double max_pose_gap_s = 10.0;       // a longer gap between poses is not counted as observation
};

struct HumanSlotLayers {
  TiledLayer passes;
  TiledLayer person_seconds;
  TiledLayer observed_seconds;
};
using HumanLayersBySlot = std::map<int, HumanSlotLayers>;

class HumanLayerAccumulator {
 public:
  HumanLayerAccumulator(geometry::GridGeometry geometry, SlotScheme slots, HumanLayerConfig config);

  // points must be sorted by t with unique t (MapStore normalises tracks before this). With the
  // robot's poses, only what happened inside its footprint counts: a point farther from the robot
  // than the footprint radius (or at a time no pose interval covers) adds nothing, nor does a
  // segment ending there, so person-seconds never land in cells that were not being observed
  // (a lidar tracks people farther than the footprint reaches, which would otherwise inflate
  // those cells' presence).
  void AddTrack(const std::vector<TrackPoint>& points, std::span<const Pose> robot = {});
  // The same with several robots at once: a point counts if it is inside any one's footprint.
  void AddTrack(const std::vector<TrackPoint>& points,
                const std::vector<std::span<const Pose>>& robots);
  // From now on footprints count only the cells the static map lets the robot see (see
  // visibility.h). The map must outlive the accumulator; one with another cell size is ignored
  // (returns false).
  bool UseStaticMap(const StaticMap& map);
  // poses must be sorted by t. Each interval [t_k, t_k+1) counts the footprint around pose k.
  void AddFootprintPath(const std::vector<Pose>& poses);
  // Several robots' paths at once (each sorted by t): a cell inside more than one footprint at
  // the same moment is observed once, for the union of the footprints over time. Only the time
  // within [from, to) counts.
  void AddFootprintPaths(const std::vector<std::span<const Pose>>& paths,
                         double from = -std::numeric_limits<double>::infinity(),
                         double to = std::numeric_limits<double>::infinity());
  // Every cell of the inclusive box [min, max] is observed during [t0, t1).
  void AddObservedBox(geometry::CellIndex min, geometry::CellIndex max, double t0, double t1);

  const HumanLayersBySlot& layers() const { return layers_; }
  HumanLayersBySlot Release() { return std::move(layers_); }
  // Seconds of track time that were rasterised (segments no longer than max_track_gap_s).
  double rasterised_track_seconds() const { return rasterised_track_seconds_; }

 private:
  struct Visit {
    int slot;
    geometry::CellIndex cell;
    auto operator<=>(const Visit&) const = default;
  };

  HumanSlotLayers& Slot(int slot);
  void RasteriseSegment(int slot, geometry::Position a, geometry::Position b, double dt);
  // Whether each point is inside the robot's footprint (all of them without poses).
  std::vector<bool> InFootprint(const std::vector<TrackPoint>& points,
                                const std::vector<std::span<const Pose>>& robots) const;
  // The pose whose interval [t_k, t_k+1) holds t (the last pose ends the last interval), or
  // nullptr if none does or the interval is a gap.
  const Pose* PoseAt(std::span<const Pose> robot, double t) const;
  // The cells of the footprint around `centre`, as runs along rows.
  void FootprintRuns(geometry::Position centre, std::vector<CellRun>* runs);
  // Footprints are stamped as run starts and ends per row ("difference rows", in whole
  // microseconds so +dt and -dt cancel exactly) and integrated once per path: the cost of a
  // stamp is its row count, not its area.
  void StampDisc(TiledLayer& row_diffs, geometry::Position centre, int64_t dt_us);
  void StampRuns(TiledLayer& row_diffs, const std::vector<CellRun>& runs, int64_t dt_us);
  void IntegrateRowDiffs(const std::map<int, TiledLayer>& row_diffs);

  geometry::GridGeometry geometry_;
  SlotScheme slots_;
  HumanLayerConfig config_;
  HumanLayersBySlot layers_;
  int cached_slot_ = -1;
  HumanSlotLayers* cached_layers_ = nullptr;
  std::vector<Visit> visits_;  // cells the current track entered, reused between tracks
  double rasterised_track_seconds_ = 0.0;
  std::optional<VisibilityCalculator> visibility_;
  std::vector<CellRun> runs_;  // scratch of StampDisc and AddFootprintPaths
};

}  // namespace cleanmap::maps

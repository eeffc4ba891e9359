// How right a replayed mission's dirt layer is, against the simulator's spills (truth/dirt.csv
// of a mission log): the cells the floor camera observed, those the median filter left dirty, how
// many of them are nowhere near a spill, which spills the robot saw and whether the layer has
// them, and how many dirt spots the mission report lists for them.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "geometry/grid_geometry.h"
#include "maps/tiled_layer.h"
#include "missionlog/mission_log.h"

namespace cleanmap::sim {

struct DirtMapEvalConfig {
  double margin_m = 0.2;  // a dirty cell this far beyond a spill's rim is still that spill's
  // A spill counts as seen if the robot drove over it (scrubbing it away) at least this long
  // after it appeared: the floor camera, a metre ahead, saw it first.
  double min_seen_s = 3.0;
};

struct TrueSpill {
  double x = 0, y = 0, radius = 0, t_appear = 0, t_cleaned = 0;
};

// Sums over missions (Add); the scores are derived from the sums.
struct DirtMapEval {
  int cells_observed = 0, dirty_cells = 0;
  int false_dirty_cells = 0;  // dirty, and beyond the margin of every spill of the mission
  int spills = 0, spills_seen = 0, spills_found = 0;  // found: a dirty cell within the margin
  int dirt_spots = 0;                                 // of the mission report
  int spots_on_spills = 0;        // spots whose centre lies within the margin of a spill
  std::vector<TrueSpill> missed;  // seen, not found

  double false_dirty_fraction() const;  // of the cells observed
  double spill_recall() const;          // of the spills seen
  double spots_per_spill() const;       // report spots per spill seen
  void Add(const DirtMapEval& other);
};

std::vector<TrueSpill> ReadTrueSpills(const missionlog::MissionLog& log);
// The spills the robot saw (see DirtMapEvalConfig::min_seen_s).
bool SpillWasSeen(const missionlog::MissionLog& log, const TrueSpill& spill,
                  const DirtMapEvalConfig& config);

// `state`: the mission's dirt-state layer (1 dirty, 0 clean, NaN unobserved); `spots`: the centres
// of the report's dirt spots.
DirtMapEval EvaluateDirtMap(const missionlog::MissionLog& log, const maps::TiledLayer& state,
                            const geometry::GridGeometry& geometry,
                            std::span<const Eigen::Vector2d> spots,
                            const DirtMapEvalConfig& config);

}  // namespace cleanmap::sim

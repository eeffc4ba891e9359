// The temporal median filter of a mission's dirt observations.
//
// A floor camera sees each map cell in several frames as the robot passes. Specular highlights and
// moving shadows make single frames look dirty; real dirt stays. So a cell's state for one pass is
// the median of that pass's observations: dirty only if strictly more than half of them were
// dirty, each weighed by the pixels it judged up to those of a cell seen well (`samples`, at most
// 400: a good view of a spill outweighs a far glimpse of the cell's edge, and a nearer view counts
// no more than a good one; a tie is clean: a 1-of-2 sighting of equal weight is not yet
// evidence). A mission may pass a cell more than
// once (passes: observations no more than `pass_gap_s` apart), and the floor changes in between:
// a spill the robot scrubbed is clean on its way back, a spill made after its first pass was not
// there then. The mission found dirt in a cell if any pass did: its state is dirty, with that
// pass's median score and middle time (the last such pass); otherwise clean, with the last pass's.
// Cells without observations are unknown.
#pragma once

#include <vector>

#include "geometry/grid_geometry.h"
#include "maps/mission_data.h"

namespace cleanmap::maps {

struct CellDirtState {
  geometry::CellIndex cell;
  bool dirty = false;
  double median_score = 0.0;
  double median_t = 0.0;  // time of the pass's middle observation: decides the cell's slot
  int observations = 0;
  int dirty_observations = 0;
};

// One entry per observed cell, sorted by cell index.
std::vector<CellDirtState> MedianFilterDirt(const geometry::GridGeometry& geometry,
                                            std::vector<DirtObservation> observations,
                                            double pass_gap_s = 30.0);

}  // namespace cleanmap::maps

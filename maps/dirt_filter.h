// The temporal median filter of a mission's dirt observations.
//
// A floor camera sees each map cell in several frames as the robot passes. Specular highlights and
// moving shadows make single frames look dirty; real dirt stays. So a cell's state for the mission
// is the median of its observations: dirty only if strictly more than half of them were dirty (a
// tie is clean: a 1-of-2 sighting is not yet evidence), with the median score beside it. Cells
// without observations are unknown.
#pragma once

#include <vector>

#include "geometry/grid_geometry.h"
#include "maps/mission_data.h"

namespace cleanmap::maps {

struct CellDirtState {
  geometry::CellIndex cell;
  bool dirty = false;
  double median_score = 0.0;
  double median_t = 0.0;  // time of the middle observation: decides the cell's slot
  int observations = 0;
  int dirty_observations = 0;
};

// One entry per observed cell, sorted by cell index.
std::vector<CellDirtState> MedianFilterDirt(const geometry::GridGeometry& geometry,
                                            std::vector<DirtObservation> observations);

}  // namespace cleanmap::maps

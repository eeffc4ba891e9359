// Joining pieces of trajectories into chains, shared by stitching (track_stitching.h) and
// re-identification (reidentification.h): candidate pairs (a piece that ends, a later one that
// starts) with a cost, the cheapest joined first, each end and each start at most once, and a
// pair skipped when either piece has another way on nearly as cheap.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "perception/tracking/people_tracker.h"

namespace cleanmap::perception {

struct JoinCandidate {
  double cost = 0.0;
  size_t from = 0, to = 0;  // indices into the tracks: `from` ends before `to` starts
};

// Whether two pieces compete to follow (or precede) the same piece; by default any two do.
using Rivals = std::function<bool(size_t, size_t)>;

// A pair is ambiguous when another candidate of its end (a rival start) or of its start (a
// rival end) costs less than cost / ambiguity_ratio. Returns the tracks with every chain merged
// into its first piece, in the order of `tracks`.
std::vector<FinishedTrack> JoinChains(std::vector<FinishedTrack> tracks,
                                      std::vector<JoinCandidate> pairs, double ambiguity_ratio,
                                      const Rivals& rivals = {});

}  // namespace cleanmap::perception

// Re-joining the pieces of one person's trajectory. The tracker drops a track once its position
// is too uncertain to gate on (a second or less without a detection), so a person hidden behind a
// shelf end or another person for a second or two comes back as a new track, and "people met"
// counts them twice. Offline, with every track's whole history known, a track that ends and one
// that starts soon after where the first would have walked to are one person: each such pair is
// scored by how far apart their constant-velocity extrapolations are at the middle of the gap,
// against a radius that grows with the gap, and the closest pairs are joined first, each end and
// each start at most once (so a chain of pieces becomes one track), unless another way on that
// overlaps it in time is nearly as good. A join that would skip a piece that could come between
// the two is not a candidate.
#pragma once

#include <vector>

#include "perception/tracking/people_tracker.h"

namespace cleanmap::perception {

struct StitchingConfig {
  bool enabled = true;
  double max_gap_s = 8.0;            // hidden longer than this: a new person, as far as we know
  double base_radius_m = 0.5;        // extrapolations closer than this at once are one person...
  double radius_per_s = 0.5;         // ...and the radius grows this much per second of gap
  double max_extrapolation_s = 1.0;  // constant velocity for this long, then standing still
  double velocity_window_s = 1.0;    // a piece's end (start) velocity: over its last (first) second
  // A pair is joined only if no other way on for either piece costs less than 1 / this ratio
  // times as much: two people walking close together are not guessed between.
  double ambiguity_ratio = 0.5;
};

// The tracks with every stitched chain merged into its first piece (its id), in order of id.
std::vector<FinishedTrack> StitchTracks(std::vector<FinishedTrack> tracks,
                                        const StitchingConfig& config);

}  // namespace cleanmap::perception

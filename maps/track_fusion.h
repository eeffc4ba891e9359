// One person tracked by several robots at once is one person: the trajectories the robots of a
// site recorded over the same time are associated in the map frame and fused before they are
// accumulated (human_layers.h), so a fleet does not count a person once per robot that saw them.
//
// Two tracks of different robots are the same person when they overlap in time for at least
// min_overlap_s and, over that overlap, lie within max_distance_m of each other on average (the
// robots' trackers each see the person with their own noise and lag; two people walking side by
// side are ~0.5-0.7 m apart, shoulder to shoulder). Associations chain (a-b, b-c: one person),
// closest pairs first, but never into one person two tracks one robot had at the same time.
// A fused track has every time of its members; where several cover a time, its position is
// their mean there.
#pragma once

#include <vector>

#include "maps/mission_data.h"

namespace cleanmap::maps {

struct TrackFusionConfig {
  double max_distance_m = 0.4;
  double min_overlap_s = 1.0;
};

// Per robot its tracks (points sorted by t with unique t); returns every person once.
std::vector<std::vector<TrackPoint>> FuseRobotTracks(
    const std::vector<std::vector<std::vector<TrackPoint>>>& per_robot,
    const TrackFusionConfig& config = {});

}  // namespace cleanmap::maps

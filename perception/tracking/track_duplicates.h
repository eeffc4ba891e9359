// One person followed twice. The tracker starts a track from detections no track claims, so a
// second detection of someone already followed (their legs seen by the laser apart from the
// lidar's cluster, an arm or a bag swung clear of the body) can start a second track beside
// theirs, which lives a second or two before it starves; "people met" then counts them twice and
// their person-seconds twice. Offline, with every track's history known, a track that stays with
// a longer one for nearly all its life (its points within `radius_m` of where the longer one was
// at the same moment) is that person again and is dropped: the longer one already holds them.
// On simulated airports these were suitcases and luggage trolleys half a metre from the person
// pulling or pushing them; two people walking side by side keep their centres 0.6 m or more
// apart.
#pragma once

#include <vector>

#include "perception/tracking/people_tracker.h"

namespace cleanmap::perception {

struct DuplicateConfig {
  bool enabled = true;
  double radius_m = 0.5;
  double min_share = 0.8;  // of a track's points that must be that close to the longer one
};

// The tracks without those that shadow a longer one (more points), in their order otherwise.
std::vector<FinishedTrack> DropDuplicateTracks(std::vector<FinishedTrack> tracks,
                                               const DuplicateConfig& config);

}  // namespace cleanmap::perception

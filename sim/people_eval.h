// How right a replayed mission's people are, against the simulator's truth (truth/people.csv and
// truth/walls.csv of a mission log): the person-seconds on blocks of the floor, as the human layers
// store them, and the tracks, frame by frame (CLEAR-MOT) and trajectory by trajectory (IDF1).
//
// The truth is what the robot could have seen: people within `sight_range_m` of the robot with no
// wall or shelf footprint on the line between them, cut into pieces where they leave sight. Its
// person-seconds are rasterised by the same rules as the replayed ones (maps/human_layers.h).
#pragma once

#include <span>
#include <vector>

#include "maps/human_layers.h"
#include "maps/mission_data.h"
#include "maps/tiled_layer.h"
#include "missionlog/mission_log.h"
#include "perception/tracking/clear_mot.h"
#include "perception/tracking/identity_score.h"

namespace cleanmap::sim {

struct PeopleEvalConfig {
  double sight_range_m = 10.0;   // lidar-to-person distance that counts as visible
  double block_m = 1.0;          // person-seconds are compared on blocks of this side
  double match_m = 0.5;          // a track point this close to a true person matches them
  double max_track_gap_s = 1.0;  // a track is interpolated only between points this close in time
  // A person back in sight after longer than this out of it is met again: a new encounter. A
  // robot cleaning aisle by aisle meets the same shopper many times, minutes apart, and no
  // tracker can know them again without something that tells people apart; within this gap the
  // tracker's stitching should (its max_gap_s).
  double encounter_gap_s = 8.0;
};

// Sums over missions (Add); the scores are derived from the sums.
struct PeopleEval {
  double replayed_person_seconds = 0, visible_person_seconds = 0;
  double replayed_in_true_blocks = 0;  // replayed person-seconds in blocks someone truly was
  double dot = 0, replayed_sq = 0, visible_sq = 0;  // over blocks, for the cosine
  int people_in_sight = 0;                          // distinct true people seen at some time
  int encounters = 0;           // times a person came into sight (see encounter_gap_s)
  int tracks = 0;               // stored tracks, but for those only ever on people out of sight...
  int tracks_out_of_sight = 0;  // ...which are these
  // Visible people, frame by frame, and those of them with someone else across the line of sight
  // in front: the visibility test above counts them, though the lidar sees little of them.
  int sightings = 0, sightings_behind_people = 0;
  perception::ClearMot mot;
  perception::IdentityScore identity;

  double ratio() const;      // replayed / visible person-seconds
  double cosine() const;     // of the two block vectors
  double precision() const;  // share of replayed person-seconds in true blocks
  double tracks_per_person() const;
  double tracks_per_encounter() const;
  double behind_people_share() const;  // of the sightings
  void Add(const PeopleEval& other);
};

// The simulator's people as the robot could have seen them (see above), one track per piece.
std::vector<maps::Track> VisibleTruth(const missionlog::MissionLog& log, double sight_range_m);

// The person-seconds layer of tracks seen from the log's poses, by the store's rules (what
// MapStore::ReadMissionLayer(kPersonSeconds) gives for a mission with these tracks).
maps::TiledLayer PersonSecondsOf(const missionlog::MissionLog& log,
                                 std::span<const maps::Track> tracks,
                                 const maps::HumanLayerConfig& human);

// `tracks` and `person_seconds` are what the store holds for the replayed mission
// (MapStore::ReadMissionTracks and ReadMissionLayer(kPersonSeconds)); `human` the store's rules.
PeopleEval EvaluatePeople(const missionlog::MissionLog& log, std::span<const maps::Track> tracks,
                          const maps::TiledLayer& person_seconds,
                          const maps::HumanLayerConfig& human, const PeopleEvalConfig& config);

}  // namespace cleanmap::sim

// The pure half of storing a mission: from what one mission recorded (robot path, people's
// trajectories, dirt observations) to what it adds to the site's layers, per stored layer and
// time slot. No database here: mapstore applies the result as a delta against what the mission
// contributed before, so recomputing a mission never counts it twice.
#pragma once

#include <map>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "maps/human_layers.h"
#include "maps/layers.h"
#include "maps/mission_data.h"
#include "maps/static_map.h"
#include "maps/tiled_layer.h"

namespace cleanmap::maps {

// Without robot poses the observed area is the tracks' bounding box; beyond this many cells that
// guess means nothing and the mission is refused.
inline constexpr double kMaxObservedBoxCells = 4'000'000;

// Slot of layers kept per mission only (the dirt state and score of its median filter).
inline constexpr int kMissionOnlySlot = -1;

struct MissionRecord {
  const Site* site = nullptr;
  std::optional<double> start_t, end_t;
  std::vector<Pose> poses;  // by time
  std::vector<std::vector<TrackPoint>> tracks;
  std::vector<DirtObservation> dirt;
  const StaticMap* static_map = nullptr;  // what walls hid from the robot, if known
};

using ContributionKey = std::pair<StoredLayer, int>;  // (layer, slot or kMissionOnlySlot)
using MissionContribution = std::map<ContributionKey, TiledLayer>;

// Throws InvalidInput for a mission without poses whose tracks spread over more than
// kMaxObservedBoxCells.
MissionContribution ComputeMissionContribution(const std::string& mission_id,
                                               const MissionRecord& record,
                                               const HumanLayerConfig& config);

// The human layers (passes, person-seconds, observed seconds per slot) of missions several
// robots recorded at one site over overlapping times: the union of their footprints over time
// (HumanLayerAccumulator::AddFootprintPaths) and their tracks fused across robots
// (track_fusion.h), so a cell two robots saw at once is observed once and a person both tracked
// is one person; over the time within [from, to) only. The records share the site (and its
// static map, of the first); each must have at least two poses.
MissionContribution ComputeJointHumanLayers(const std::vector<const MissionRecord*>& records,
                                            const HumanLayerConfig& config, double from, double to);

// Passes, person-seconds and observed seconds: the layers joint missions share.
bool IsHumanLayer(StoredLayer layer);

}  // namespace cleanmap::maps

// Layer names. Stored layers are accumulated per (site, slot) and kept per mission so a mission can
// be recomputed or re-imported without counting twice; derived layers are computed on read.
#pragma once

#include <optional>
#include <string_view>

namespace cleanmap::maps {

enum class StoredLayer : int {
  kPasses = 1,           // distinct trajectories that entered the cell
  kPersonSeconds = 2,    // seconds people spent in the cell
  kObservedSeconds = 3,  // seconds the cell was inside the robot's sensor footprint
  kDirtObserved = 4,     // missions that observed the cell (per slot)
  kDirtDirty = 5,        // missions whose median state for the cell was dirty (per slot)
  kDirtState = 6,        // per mission only: 1 dirty, 0 clean, NaN unknown
  kDirtScore = 7,        // per mission only: median detector score, NaN unknown
};

enum class LayerName {
  kPasses,
  kPersonSeconds,
  kObservedSeconds,
  kPresence,  // person_seconds / observed_seconds: expected people in the cell at a random instant
  kDirt,      // per slot: dirty / observed frequency; per mission: the median state
  kDirtObserved,
  kDirtDirty,
  kDirtScore,
};

std::optional<LayerName> ParseLayerName(std::string_view name);
std::string_view ToString(LayerName name);

// True for layers that exist per slot (all but the mission-only dirt state and score).
// Which model predicts the presence layer for an instant (planning/cell_presence.h): the slot
// histogram, FreMEn, or per cell the histogram where it was watched long enough, else FreMEn.
enum class CellPresenceModel { kHistogram, kFremen, kBest };
const char* ToString(CellPresenceModel model);
std::optional<CellPresenceModel> ParseCellPresenceModel(std::string_view name);

constexpr bool IsSlotLayer(StoredLayer l) {
  return l != StoredLayer::kDirtState && l != StoredLayer::kDirtScore;
}

}  // namespace cleanmap::maps

// How the layers a client asks for (maps::LayerName) derive from the stored ones
// (maps::StoredLayer): cell-wise masks and ratios over the union of their tiles, NaN wherever
// nothing was observed. No database here; mapstore-internal.
#pragma once

#include <functional>

#include "maps/layers.h"
#include "maps/tiled_layer.h"

namespace cleanmap::mapstore {

// `read` gives one stored layer of the slot (or, if `of_mission`, the mission) being queried.
// Throws InvalidInput for dirt_score of a slot (it is kept per mission only).
maps::TiledLayer DeriveLayer(maps::LayerName layer, bool of_mission,
                             const std::function<maps::TiledLayer(maps::StoredLayer)>& read);

}  // namespace cleanmap::mapstore

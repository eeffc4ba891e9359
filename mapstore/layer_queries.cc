#include "mapstore/layer_queries.h"

#include <set>

#include "common/errors.h"
#include "mapstore/store_util.h"

namespace cleanmap::mapstore {
namespace {

// Cell-wise combination of two fill-0 layers into a NaN-filled result over the union of tiles.
template <typename F>
maps::TiledLayer Combine(const maps::TiledLayer& a, const maps::TiledLayer& b, F f) {
  maps::TiledLayer out(kNaN);
  std::set<geometry::TileIndex> keys;
  for (const auto& [t, tile] : a.tiles()) keys.insert(t);
  for (const auto& [t, tile] : b.tiles()) keys.insert(t);
  static const maps::Tile kZero{};
  for (const geometry::TileIndex& t : keys) {
    const maps::Tile* ta = a.FindTile(t);
    const maps::Tile* tb = b.FindTile(t);
    const maps::Tile& va = ta ? *ta : kZero;
    const maps::Tile& vb = tb ? *tb : kZero;
    maps::Tile& dst = out.MutableTile(t);
    for (int k = 0; k < geometry::kCellsPerTile; ++k) dst[k] = f(va[k], vb[k]);
  }
  return out;
}

}  // namespace

maps::TiledLayer DeriveLayer(maps::LayerName layer, bool of_mission,
                             const std::function<maps::TiledLayer(maps::StoredLayer)>& read) {
  auto known_where_observed = [&](maps::StoredLayer value_layer) {
    return Combine(read(value_layer), read(maps::StoredLayer::kObservedSeconds),
                   [](double v, double observed) { return observed > 0 || v > 0 ? v : kNaN; });
  };
  switch (layer) {
    case maps::LayerName::kPasses:
      return known_where_observed(maps::StoredLayer::kPasses);
    case maps::LayerName::kPersonSeconds:
      return known_where_observed(maps::StoredLayer::kPersonSeconds);
    case maps::LayerName::kObservedSeconds:
      return Combine(read(maps::StoredLayer::kObservedSeconds), maps::TiledLayer(),
                     [](double v, double) { return v > 0 ? v : kNaN; });
    case maps::LayerName::kPresence:
      return Combine(
          read(maps::StoredLayer::kPersonSeconds), read(maps::StoredLayer::kObservedSeconds),
          [](double ps, double observed) { return observed > 0 ? ps / observed : kNaN; });
    case maps::LayerName::kDirt:
      if (of_mission) return read(maps::StoredLayer::kDirtState);
      return Combine(
          read(maps::StoredLayer::kDirtDirty), read(maps::StoredLayer::kDirtObserved),
          [](double dirty, double observed) { return observed > 0 ? dirty / observed : kNaN; });
    case maps::LayerName::kDirtObserved:
      return Combine(read(maps::StoredLayer::kDirtObserved), maps::TiledLayer(),
                     [](double v, double) { return v > 0 ? v : kNaN; });
    case maps::LayerName::kDirtDirty:
      return Combine(read(maps::StoredLayer::kDirtDirty), read(maps::StoredLayer::kDirtObserved),
                     [](double v, double observed) { return observed > 0 ? v : kNaN; });
    case maps::LayerName::kDirtScore:
      if (!of_mission) {
        throw InvalidInput("dirt_score is kept per mission only; ask with a mission");
      }
      return read(maps::StoredLayer::kDirtScore);
  }
  throw InvalidInput("unknown layer");
}

}  // namespace cleanmap::mapstore

// The per-cell presence models (cell_presence.h) of a site, built from its stored slot layers,
// and the layer queries that need them: a presence layer predicted for an instant. Built spectra
// are cached per site and data version: building takes seconds on a big site, a prediction from
// built spectra milliseconds. Thread-safe.
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "maps/layers.h"
#include "maps/tiled_layer.h"
#include "mapstore/map_store.h"
#include "planning/cell_presence.h"

namespace cleanmap::planning {

class CellPresenceLayers {
 public:
  explicit CellPresenceLayers(mapstore::MapStore& store) : store_(store) {}

  std::map<geometry::TileIndex, CellSpectrumTile> BuildCellSpectra(
      const std::string& site_id, const CellPresenceConfig& config = {});
  // People per cell at `at` by `model` (histogram, FreMEn or the best of the two per cell).
  maps::TiledLayer Predict(const std::string& site_id, double at, maps::CellPresenceModel model);
  // How the models do on the missions that started in [holdout_from, holdout_to) when trained on
  // those before.
  CellPresenceEvaluation Evaluate(const std::string& site_id, double holdout_from,
                                  double holdout_to = std::numeric_limits<double>::infinity(),
                                  const CellPresenceConfig& config = {});
  // Any layer query: a slot or a mission from the store, an instant predicted.
  maps::TiledLayer Query(const std::string& site_id, maps::LayerName layer,
                         const mapstore::LayerSelector& which);

 private:
  struct Built {
    int64_t data_version = -1;
    std::shared_ptr<const std::map<geometry::TileIndex, CellSpectrumTile>> spectra;
  };
  std::shared_ptr<const std::map<geometry::TileIndex, CellSpectrumTile>> SpectraOf(
      const std::string& site_id);

  mapstore::MapStore& store_;
  std::mutex mutex_;
  std::map<std::string, Built> built_;
};

}  // namespace cleanmap::planning

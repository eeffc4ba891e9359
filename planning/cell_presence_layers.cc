#include "planning/cell_presence_layers.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.h"
#include "maps/time_slots.h"
#include "mapstore/limits.h"

namespace cleanmap::planning {
namespace {

const maps::Tile kZeroTile{};

constexpr geometry::TileIndex kAllTilesMin{std::numeric_limits<int32_t>::min(),
                                           std::numeric_limits<int32_t>::min()};
constexpr geometry::TileIndex kAllTilesMax{std::numeric_limits<int32_t>::max(),
                                           std::numeric_limits<int32_t>::max()};

const maps::Tile& TileOr(const maps::TiledLayer* layer, geometry::TileIndex t) {
  if (layer == nullptr) return kZeroTile;
  const maps::Tile* tile = layer->FindTile(t);
  return tile ? *tile : kZeroTile;
}

// Weighted error sums of one model over held-out samples.
struct ErrorSums {
  double abs = 0.0, squared = 0.0, weight = 0.0;
  size_t samples = 0;
  void Add(double predicted, double actual, double w) {
    const double d = predicted - actual;
    abs += w * std::abs(d);
    squared += w * d * d;
    weight += w;
    ++samples;
  }
  PredictionError Result() const {
    PredictionError e;
    e.samples = samples;
    if (weight > 0) {
      e.mae = abs / weight;
      e.rmse = std::sqrt(squared / weight);
    }
    return e;
  }
};

// Person-seconds over observed seconds of one cell of a layer pair; nullopt if never observed.
std::optional<double> CellMean(const maps::TiledLayer& person_seconds,
                               const maps::TiledLayer& observed, geometry::TileIndex t,
                               size_t offset) {
  const maps::Tile* obs = observed.FindTile(t);
  if (obs == nullptr || !((*obs)[offset] > 0)) return std::nullopt;
  return TileOr(&person_seconds, t)[offset] / (*obs)[offset];
}

using MissionSlotLayers = std::map<std::pair<std::string, int>, maps::TiledLayer>;

// The training missions' slot aggregates, as the store would hold them, and their sums over all
// slots: the static mean is the plain mean of all training, opening hours or not.
struct Training {
  std::map<int, maps::TiledLayer> person_seconds, observed;
  maps::TiledLayer all_person_seconds, all_observed;
};

Training TrainingOf(const MissionSlotLayers& observed, const MissionSlotLayers& person_seconds,
                    const std::map<std::string, bool>& held_out) {
  Training train;
  for (const auto& [key, layer] : observed) {
    const auto when = held_out.find(key.first);
    if (when == held_out.end() || when->second) continue;
    train.observed[key.second].Add(layer);
    train.all_observed.Add(layer);
    const auto ps = person_seconds.find(key);
    if (ps == person_seconds.end()) continue;
    train.person_seconds[key.second].Add(ps->second);
    train.all_person_seconds.Add(ps->second);
  }
  return train;
}

}  // namespace

std::map<geometry::TileIndex, CellSpectrumTile> CellPresenceLayers::BuildCellSpectra(
    const std::string& site_id, const CellPresenceConfig& config) {
  const maps::Site site = store_.GetSite(site_id);
  const std::vector<bool> open = OpenSlots(site);
  // The free function of cell_presence.h over the slot aggregates of the open hours.
  return planning::BuildCellSpectra(
      OpenSlotsOf(store_.ReadSlotLayers(site_id, maps::StoredLayer::kPersonSeconds, kAllTilesMin,
                                        kAllTilesMax),
                  open),
      OpenSlotsOf(store_.ReadSlotLayers(site_id, maps::StoredLayer::kObservedSeconds, kAllTilesMin,
                                        kAllTilesMax),
                  open),
      site.slot_minutes, config);
}

std::shared_ptr<const std::map<geometry::TileIndex, CellSpectrumTile>>
CellPresenceLayers::SpectraOf(const std::string& site_id) {
  const int64_t version = store_.DataVersion(site_id);  // first: a later change only makes us older
  std::lock_guard lock(mutex_);
  Built& built = built_[site_id];
  if (built.data_version != version || !built.spectra) {
    built.spectra = std::make_shared<const std::map<geometry::TileIndex, CellSpectrumTile>>(
        BuildCellSpectra(site_id, CellPresenceConfig{}));
    built.data_version = version;
  }
  return built.spectra;
}

maps::TiledLayer CellPresenceLayers::Predict(const std::string& site_id, double at,
                                             maps::CellPresenceModel model) {
  const maps::Site site = store_.GetSite(site_id);
  if (!mapstore::ValidInstant(at)) throw InvalidInput("the instant must be in 1970-9999");
  const maps::SlotScheme slots(site.timezone, site.slot_minutes);
  const int slot = slots.SlotAt(at);
  const std::vector<bool> open = OpenSlots(site);
  // While closed, the histogram of the closed slots answers whatever the model; FreMEn learnt
  // the open hours only.
  const bool fremen_only = model == maps::CellPresenceModel::kFremen && SlotOpen(open, slot);
  // The histogram's pools: the slot layers of the same time of day on every day, or while
  // closed those of every slot (FreMEn alone needs none of them).
  std::map<int, maps::TiledLayer> person_seconds, observed;
  if (!SlotOpen(open, slot)) {
    person_seconds = store_.ReadSlotLayers(site.id, maps::StoredLayer::kPersonSeconds, kAllTilesMin,
                                           kAllTilesMax);
    observed = store_.ReadSlotLayers(site.id, maps::StoredLayer::kObservedSeconds, kAllTilesMin,
                                     kAllTilesMax);
  } else if (!fremen_only) {
    for (const int same_time : SameTimeOfDay(slot, SlotsPerDay(site.slot_minutes))) {
      person_seconds[same_time] =
          store_.ReadSlotLayer(site.id, maps::StoredLayer::kPersonSeconds, same_time);
      observed[same_time] =
          store_.ReadSlotLayer(site.id, maps::StoredLayer::kObservedSeconds, same_time);
    }
  }
  const PooledCellHistogram histogram(person_seconds, observed, slot, site.slot_minutes, open);
  const double tow = slots.LocalSecondsOfWeek(at);
  const CellPresenceConfig config;
  const auto spectra = SpectraOf(site.id);
  maps::TiledLayer out(std::numeric_limits<double>::quiet_NaN());
  for (const auto& [t, spectrum] : *spectra) {
    maps::Tile& cells = out.MutableTile(t);
    for (int offset = 0; offset < geometry::kCellsPerTile; ++offset) {
      if (!spectrum.Observed(offset)) continue;
      const auto o = static_cast<size_t>(offset);
      // The histogram answers where the cell was watched at this time of day on some day.
      const auto h = fremen_only ? PooledCellHistogram::Estimate{}
                                 : histogram.At(t, offset, spectrum.Mean(offset),
                                                config.histogram_prior_seconds);
      if (h.pool != SlotPool::kAll) {
        cells[o] = h.value;
      } else if (model != maps::CellPresenceModel::kHistogram) {
        cells[o] = *spectrum.Predict(offset, tow);
      }
    }
  }
  return out;
}

CellPresenceEvaluation CellPresenceLayers::Evaluate(const std::string& site_id, double holdout_from,
                                                    double holdout_to,
                                                    const CellPresenceConfig& config) {
  const maps::Site site = store_.GetSite(site_id);
  std::map<std::string, bool> held_out;  // mission id -> started in the held-out period
  for (const maps::Mission& m : store_.ListMissions(site_id)) {
    if (!m.start_t || *m.start_t >= holdout_to) continue;  // neither trained on nor scored
    held_out[m.id] = *m.start_t >= holdout_from;
  }
  const auto person_seconds = store_.ReadMissionSlotLayers(
      site_id, maps::StoredLayer::kPersonSeconds, kAllTilesMin, kAllTilesMax);
  const auto observed = store_.ReadMissionSlotLayers(site_id, maps::StoredLayer::kObservedSeconds,
                                                     kAllTilesMin, kAllTilesMax);
  auto person_seconds_of = [&](const std::pair<std::string, int>& key) -> const maps::TiledLayer* {
    const auto it = person_seconds.find(key);
    return it == person_seconds.end() ? nullptr : &it->second;
  };

  const Training train = TrainingOf(observed, person_seconds, held_out);
  const auto& [train_ps, train_obs, plain_ps, plain_obs] = train;
  const std::vector<bool> open = OpenSlots(site);
  const std::map<geometry::TileIndex, CellSpectrumTile> spectra = planning::BuildCellSpectra(
      OpenSlotsOf(train_ps, open), OpenSlotsOf(train_obs, open), site.slot_minutes, config);

  CellPresenceEvaluation result;
  ErrorSums static_mean, hist, fremen, best;
  size_t fremen_chosen = 0;
  double order_sum = 0.0;
  std::map<int, PooledCellHistogram> histograms;  // per held-out slot
  for (const auto& [key, layer] : observed) {
    const auto when = held_out.find(key.first);
    if (when == held_out.end() || !when->second) continue;
    const int slot = key.second;
    const double tow = SlotCentreOfWeek(slot, site.slot_minutes);
    const PooledCellHistogram& histogram =
        histograms.try_emplace(slot, train_ps, train_obs, slot, site.slot_minutes, open)
            .first->second;
    for (const auto& [t, obs_tile] : layer.tiles()) {
      const maps::Tile& ps_tile = TileOr(person_seconds_of(key), t);
      const auto cells = spectra.find(t);
      for (int offset = 0; offset < geometry::kCellsPerTile; ++offset) {
        const auto o = static_cast<size_t>(offset);
        const double w = obs_tile[o];
        if (!(w > 0)) continue;
        if (cells == spectra.end() || !cells->second.Observed(offset)) {
          ++result.unscored_cells;
          continue;
        }
        const CellSpectrumTile& cell = cells->second;
        const double actual = ps_tile[o] / w;
        const double mean = cell.Mean(offset);
        // The histogram: the slot's mean, or the same time on other days, or the cell's mean.
        const auto h = histogram.At(t, offset, mean, config.histogram_prior_seconds);
        const double f = SlotOpen(open, slot) ? *cell.Predict(offset, tow) : h.value;
        const bool use_fremen = h.pool == SlotPool::kAll;
        static_mean.Add(CellMean(plain_ps, plain_obs, t, o).value_or(mean), actual, w);
        hist.Add(h.value, actual, w);
        fremen.Add(f, actual, w);
        best.Add(use_fremen ? f : h.value, actual, w);
        if (use_fremen) ++fremen_chosen;
        order_sum += cell.BestOrder(offset);
        ++result.scored_cells;
      }
    }
  }
  result.static_mean = static_mean.Result();
  result.histogram = hist.Result();
  result.fremen = fremen.Result();
  result.best = best.Result();
  if (result.scored_cells > 0) {
    const auto n = static_cast<double>(result.scored_cells);
    result.fremen_chosen_share = static_cast<double>(fremen_chosen) / n;
    result.mean_order = order_sum / n;
  }
  return result;
}

maps::TiledLayer CellPresenceLayers::Query(const std::string& site_id, maps::LayerName layer,
                                           const mapstore::LayerSelector& which) {
  const mapstore::AtInstant* instant = which.instant();
  if (instant == nullptr) return store_.QueryLayer(site_id, layer, which);
  if (layer != maps::LayerName::kPresence) {
    throw InvalidInput("only the presence layer is predicted for an instant");
  }
  return Predict(site_id, instant->t, instant->model);
}

}  // namespace cleanmap::planning

// Per-cell presence models: the slot histogram and a FreMEn spectrum (fremen.h) for every cell.
//
// The histogram of a cell is its slot aggregates (person-seconds / observed seconds per slot of
// the week), which the map store keeps up to date mission by mission, shared across days: a
// slot's mean is drawn towards the same time of day on other days, and a slot never watched
// takes theirs (PooledCellHistogram). The spectrum of a cell is
// the running FreMEn sums over harmonics of the week of the same observations, each placed at the
// centre of its slot in local time of the week (seconds since Monday 00:00 on the site's clocks,
// like the slots: routines follow the clock). Sums that depend on the slot only are a fixed linear
// map of the slot aggregates, so the spectra are derived from them exactly, never stored twice,
// and are as current as the last committed mission. What a spectrum adds over the histogram:
// slots the robot rarely or never saw the cell in get the cell's own rhythm instead of one noisy
// look or nothing.
//
// Each cell's order (number of components) is chosen by leave-one-slot-out evaluation: every slot
// the cell was observed in is predicted from the sums without it, and the order with the least
// weighted squared error wins. The best model (CellPresenceModel::kBest) is the histogram where
// the cell was watched at that time of day on some day, FreMEn elsewhere.
//
// Values are people per cell (mean occupancy while observed). Tiles follow grid_geometry.h.
#pragma once

#include <complex>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maps/layers.h"
#include "maps/tiled_layer.h"
#include "planning/fremen.h"
#include "planning/slot_pools.h"

namespace cleanmap::planning {

struct CellPresenceConfig {
  // Harmonics of the week, a week / 1 .. / harmonics: 28 goes down to 6 h, enough for a lunch
  // peak, and hourly slots resolve it (Nyquist 2 h).
  int harmonics = 28;
  int max_order = 3;  // components per cell at most
  // How strongly a cell's slot mean is drawn towards the same time on other days, and those
  // towards the cell's mean (PooledCellHistogram), in seconds of looking. A 0.2 m cell holds a
  // person ~0.3 % of the time, one passer-by per hour of looking: below an hour a slot mean is
  // mostly noise. On simulated weeks (tests/planning/presence_models_test.cc) this pooled
  // histogram predicted held-out days better per cell than the plain slot means, FreMEn and the
  // static mean.
  double histogram_prior_seconds = 3600.0;
  // Only every harmonic_step-th harmonic is a candidate; 7 leaves a day and its fractions.
  // BuildCellSpectra uses 7 while some day of the week was never observed (as FitFremen does).
  int harmonic_step = 1;
};

// The FreMEn sums of the cells of one tile, in float32 (a site has many cells; the sums need
// ~7 significant digits).
class CellSpectrumTile {
 public:
  explicit CellSpectrumTile(const CellPresenceConfig& config = {});

  // Adds observations made in the slot centred at local time of week `tow`: per cell offset,
  // person-seconds and observed seconds (negative to take a contribution out).
  void Add(double tow, const maps::Tile& person_seconds, const maps::Tile& observed_seconds);
  // Leave-one-slot-out: scores every order's prediction of the slot at `tow` (which must have
  // been added with these values) from the sums without it. Call for every slot, then BestOrder.
  void ScoreLeftOut(double tow, const maps::Tile& person_seconds,
                    const maps::Tile& observed_seconds);

  bool Observed(int offset) const;  // any observation of the cell
  // The order (0..max_order) with the least left-out error; 0 before any scoring.
  int BestOrder(int offset) const;
  // FreMEn's expected people in the cell at local time of week `tow` (order: BestOrder if < 0);
  // nullopt for a cell never observed.
  std::optional<double> Predict(int offset, double tow, int order = -1) const;
  double Mean(int offset) const;  // the cell's mean over all its observations

  const CellPresenceConfig& config() const { return config_; }

 private:
  // Per cell: weight, weighted sum, harmonics x (value re, im), harmonics x (sampling re, im),
  // left-out squared error per order 0..max_order.
  size_t Stride() const;
  float* CellData(int offset);  // allocates the tile's storage on first use
  const float* CellData(int offset) const;
  std::vector<std::complex<double>> Rotors(double tow) const;  // per harmonic
  // Prediction at tow per order 0..max_order from the sums of `cell`, minus (ps, obs) at tow
  // (with `rotors` = Rotors(tow)) unless rotors is null.
  void PredictOrders(const float* cell, double tow, double ps, double obs,
                     const std::complex<double>* rotors, std::vector<double>* predicted) const;

  CellPresenceConfig config_;
  std::vector<float> data_;  // kCellsPerTile * Stride(), or empty when nothing was added
};

// Per tile, the spectra of slot aggregates (slot -> person-seconds, observed seconds), orders
// chosen.
std::map<geometry::TileIndex, CellSpectrumTile> BuildCellSpectra(
    const std::map<int, maps::TiledLayer>& person_seconds,
    const std::map<int, maps::TiledLayer>& observed, int slot_minutes,
    const CellPresenceConfig& config);

// Local seconds of the week at the centre of `slot` of length slot_minutes.
double SlotCentreOfWeek(int slot, int slot_minutes);

// True if every day of the week has a slot with observations.
bool EveryWeekdayObserved(const std::map<int, maps::TiledLayer>& observed, int slot_minutes);

// A cell's slot histogram that shares structure across days (slot_pools.h). A 0.2 m cell holds
// a person a fraction of a percent of the time, so a slot mean from an hour of looking is a
// passer-by or two: each level is drawn towards the wider one around it, as if it had been
// watched `prior_seconds` more showing the wider level's mean. The levels, widest first: the
// cell's mean over everything, the same time of day on any day, on the days of the same kind
// (Monday-Friday or the weekend), the slot itself. A slot never watched gets the narrowest pool
// that was. With the site's open slots known (non-empty `open_slots`), an open slot pools with
// open slots only, and a closed one with the closed slots: nobody (0) drawn towards what was
// seen in any closed slot, then in the slot itself (SlotPool::kClosed or kSlot, never kAll).
class PooledCellHistogram {
 public:
  // The layers must hold the slots at the same time of day as `slot`, and for a closed slot
  // every closed slot watched.
  PooledCellHistogram(const std::map<int, maps::TiledLayer>& person_seconds,
                      const std::map<int, maps::TiledLayer>& observed, int slot, int slot_minutes,
                      const std::vector<bool>& open_slots = {});
  // The cell's estimate for the slot; `cell_mean` is the widest level.
  struct Estimate {
    double value = 0.0;
    double watched_seconds = 0.0;    // of the narrowest level that was watched
    SlotPool pool = SlotPool::kAll;  // that level
  };
  Estimate At(geometry::TileIndex t, int offset, double cell_mean, double prior_seconds) const;

 private:
  struct Pool {
    maps::TiledLayer person_seconds, observed;
  };
  void AddTo(const std::vector<Pool*>& pools, const std::map<int, maps::TiledLayer>& person_seconds,
             const maps::TiledLayer& observed, int slot);
  bool closed_ = false;
  Pool slot_, same_kind_, any_day_;  // when closed_, any_day_ pools the closed slots
};

// Only the open slots' layers (all of them when open_slots is empty).
std::map<int, maps::TiledLayer> OpenSlotsOf(const std::map<int, maps::TiledLayer>& layers,
                                            const std::vector<bool>& open_slots);

// How well the cell models predict held-out missions (`cleanmap eval-presence`), weighted by
// observed seconds; cells never observed in training are counted, not scored.
struct CellPresenceEvaluation {
  PredictionError static_mean, histogram, fremen, best;
  size_t scored_cells = 0;           // (mission, slot, cell) samples scored
  size_t unscored_cells = 0;         // samples in cells the training never saw
  double fremen_chosen_share = 0.0;  // of scored samples, where kBest used FreMEn
  double mean_order = 0.0;           // of the cells' chosen FreMEn orders, per scored sample
};

}  // namespace cleanmap::planning

#include "planning/cell_presence.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <set>

namespace cleanmap::planning {
namespace {

constexpr double kWeekSeconds = 7 * 86400.0;
}  // namespace

double SlotCentreOfWeek(int slot, int slot_minutes) { return (slot + 0.5) * slot_minutes * 60.0; }

bool EveryWeekdayObserved(const std::map<int, maps::TiledLayer>& observed, int slot_minutes) {
  const int per_day = SlotsPerDay(slot_minutes);
  std::set<int> days;
  for (const auto& [slot, layer] : observed) {
    if (!layer.tiles().empty()) days.insert(slot / per_day);
  }
  return days.size() >= 7;
}

std::map<int, maps::TiledLayer> OpenSlotsOf(const std::map<int, maps::TiledLayer>& layers,
                                            const std::vector<bool>& open_slots) {
  if (open_slots.empty()) return layers;
  std::map<int, maps::TiledLayer> open;
  for (const auto& [slot, layer] : layers) {
    if (SlotOpen(open_slots, slot)) open.emplace(slot, layer);
  }
  return open;
}

void PooledCellHistogram::AddTo(const std::vector<Pool*>& pools,
                                const std::map<int, maps::TiledLayer>& person_seconds,
                                const maps::TiledLayer& observed, int slot) {
  const auto ps = person_seconds.find(slot);
  for (Pool* pool : pools) {
    pool->observed.Add(observed);
    if (ps != person_seconds.end()) pool->person_seconds.Add(ps->second);
  }
}

PooledCellHistogram::PooledCellHistogram(const std::map<int, maps::TiledLayer>& person_seconds,
                                         const std::map<int, maps::TiledLayer>& observed, int slot,
                                         int slot_minutes, const std::vector<bool>& open_slots)
    : closed_(!SlotOpen(open_slots, slot)) {
  if (closed_) {
    for (const auto& [other, obs] : observed) {
      if (SlotOpen(open_slots, other)) continue;
      std::vector<Pool*> pools{&any_day_};
      if (other == slot) pools.push_back(&slot_);
      AddTo(pools, person_seconds, obs, other);
    }
    return;
  }
  const int per_day = SlotsPerDay(slot_minutes);
  const bool weekend = IsWeekendSlot(slot, per_day);
  for (const int other : SameTimeOfDay(slot, per_day)) {
    const auto obs = observed.find(other);
    if (obs == observed.end() || !SlotOpen(open_slots, other)) continue;
    std::vector<Pool*> pools{&any_day_};
    if (IsWeekendSlot(other, per_day) == weekend) pools.push_back(&same_kind_);
    if (other == slot) pools.push_back(&slot_);
    AddTo(pools, person_seconds, obs->second, other);
  }
}

PooledCellHistogram::Estimate PooledCellHistogram::At(geometry::TileIndex t, int offset,
                                                      double cell_mean,
                                                      double prior_seconds) const {
  const auto o = static_cast<size_t>(offset);
  // From the widest pool in: each drawn towards the one around it. While closed, the widest
  // level is nobody.
  Estimate e =
      closed_ ? Estimate{0.0, 0.0, SlotPool::kClosed} : Estimate{cell_mean, 0.0, SlotPool::kAll};
  for (const Pool* pool : {&any_day_, &same_kind_, &slot_}) {
    const maps::Tile* obs = pool->observed.FindTile(t);
    if (obs == nullptr || !((*obs)[o] > 0)) continue;
    const maps::Tile* ps = pool->person_seconds.FindTile(t);
    const double person_seconds = ps == nullptr ? 0.0 : (*ps)[o];
    e.value = (person_seconds + prior_seconds * e.value) / ((*obs)[o] + prior_seconds);
    e.watched_seconds = (*obs)[o];
    e.pool = pool == &slot_      ? SlotPool::kSlot
             : closed_           ? SlotPool::kClosed
             : pool == &any_day_ ? SlotPool::kAnyDay
                                 : SlotPool::kSameKindOfDay;
  }
  return e;
}

CellSpectrumTile::CellSpectrumTile(const CellPresenceConfig& config) : config_(config) {
  config_.harmonics = std::clamp(config_.harmonics, 0, 1000);
  config_.max_order = std::clamp(config_.max_order, 0, config_.harmonics);
}

size_t CellSpectrumTile::Stride() const {
  return 2 + 4 * static_cast<size_t>(config_.harmonics) + static_cast<size_t>(config_.max_order) +
         1;
}

float* CellSpectrumTile::CellData(int offset) {
  if (data_.empty()) data_.assign(geometry::kCellsPerTile * Stride(), 0.0f);
  return data_.data() + static_cast<size_t>(offset) * Stride();
}

const float* CellSpectrumTile::CellData(int offset) const {
  if (data_.empty()) return nullptr;
  return data_.data() + static_cast<size_t>(offset) * Stride();
}

std::vector<std::complex<double>> CellSpectrumTile::Rotors(double tow) const {
  std::vector<std::complex<double>> rotors(static_cast<size_t>(config_.harmonics));
  for (size_t k = 1; k <= rotors.size(); ++k) {
    rotors[k - 1] = FremenRotor(tow, kWeekSeconds, static_cast<int>(k));
  }
  return rotors;
}

void CellSpectrumTile::Add(double tow, const maps::Tile& person_seconds,
                           const maps::Tile& observed_seconds) {
  const auto k_count = static_cast<size_t>(config_.harmonics);
  const std::vector<std::complex<double>> rotors = Rotors(tow);
  for (int offset = 0; offset < geometry::kCellsPerTile; ++offset) {
    const double ps = person_seconds[static_cast<size_t>(offset)];
    const double obs = observed_seconds[static_cast<size_t>(offset)];
    if (ps == 0.0 && obs == 0.0) continue;
    float* cell = CellData(offset);
    cell[0] = static_cast<float>(cell[0] + obs);
    cell[1] = static_cast<float>(cell[1] + ps);
    float* value = cell + 2;
    float* sampling = value + 2 * k_count;
    for (size_t k = 0; k < k_count; ++k) {
      value[2 * k] = static_cast<float>(value[2 * k] + ps * rotors[k].real());
      value[2 * k + 1] = static_cast<float>(value[2 * k + 1] + ps * rotors[k].imag());
      sampling[2 * k] = static_cast<float>(sampling[2 * k] + obs * rotors[k].real());
      sampling[2 * k + 1] = static_cast<float>(sampling[2 * k + 1] + obs * rotors[k].imag());
    }
    // Taking the last observation out leaves float residue: a cell must not look observed
    // because of 1e-4 s, nor keep a spectrum of rounding errors.
    if (obs != 0.0 && std::abs(cell[0]) < 1e-3f) std::fill(cell, sampling + 2 * k_count, 0.0f);
  }
}

void CellSpectrumTile::PredictOrders(const float* cell, double tow, double ps, double obs,
                                     const std::complex<double>* rotors,
                                     std::vector<double>* predicted) const {
  const auto orders = static_cast<size_t>(config_.max_order) + 1;
  predicted->assign(orders, 0.0);
  const double weight = cell[0] - obs;
  if (!(weight > 1e-3)) return;
  const double mean = std::max(0.0, (cell[1] - ps) / weight);
  const auto k_count = static_cast<size_t>(config_.harmonics);
  // StrongestComponents and PredictComponents (fremen.h) in one pass without amplitudes and
  // phases: this runs for every cell and slot of a site. Per thread, not per call.
  thread_local std::vector<std::complex<double>> gamma;
  thread_local std::vector<std::pair<double, size_t>> ranked;
  gamma.resize(k_count);
  ranked.resize(k_count);
  const float* v = cell + 2;
  const float* s = v + 2 * k_count;
  for (size_t k = 0; k < k_count; ++k) {
    std::complex<double> value(v[2 * k], v[2 * k + 1]), sampling(s[2 * k], s[2 * k + 1]);
    if (rotors != nullptr) {
      value -= ps * rotors[k];
      sampling -= obs * rotors[k];
    }
    gamma[k] = (value - mean * sampling) / weight;  // the mean's leakage removed
    ranked[k] = {std::norm(gamma[k]), k};
  }
  // Harmonics that are not candidates go to the back, and are never taken.
  const auto step = static_cast<size_t>(std::max(1, config_.harmonic_step));
  for (size_t k = 0; k < k_count; ++k) {
    if ((k + 1) % step != 0) ranked[k].first = -1.0;
  }
  const size_t n = std::min(orders - 1, k_count / step);
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(n), ranked.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  double p = mean;
  (*predicted)[0] = mean;
  for (size_t i = 0; i < n; ++i) {
    const size_t k = ranked[i].second;
    const std::complex<double> r =
        rotors != nullptr ? rotors[k] : FremenRotor(tow, kWeekSeconds, static_cast<int>(k + 1));
    p += 2.0 * std::real(gamma[k] * std::conj(r));  // amplitude * cos(omega t + phase)
    (*predicted)[i + 1] = std::max(0.0, p);
  }
  for (size_t i = n + 1; i < orders; ++i) (*predicted)[i] = (*predicted)[n];
}

void CellSpectrumTile::ScoreLeftOut(double tow, const maps::Tile& person_seconds,
                                    const maps::Tile& observed_seconds) {
  const size_t errors = 2 + 4 * static_cast<size_t>(config_.harmonics);
  std::vector<double> predicted;
  const std::vector<std::complex<double>> rotors = Rotors(tow);
  for (int offset = 0; offset < geometry::kCellsPerTile; ++offset) {
    const auto o = static_cast<size_t>(offset);
    const double weight = observed_seconds[o];
    if (!(weight > 0) || !Observed(offset)) continue;
    float* cell = CellData(offset);
    PredictOrders(cell, tow, person_seconds[o], weight, rotors.data(), &predicted);
    const double actual = person_seconds[o] / weight;
    for (size_t order = 0; order < predicted.size(); ++order) {
      const double d = predicted[order] - actual;
      float& e = cell[errors + order];
      e = static_cast<float>(e + weight * d * d);
    }
  }
}

bool CellSpectrumTile::Observed(int offset) const {
  const float* cell = CellData(offset);
  return cell != nullptr && cell[0] > 0;
}

int CellSpectrumTile::BestOrder(int offset) const {
  const float* cell = CellData(offset);
  if (cell == nullptr) return 0;
  const float* e = cell + 2 + 4 * static_cast<size_t>(config_.harmonics);
  int best = 0;
  for (int order = 1; order <= config_.max_order; ++order) {
    // A higher order has to earn its place: 1 % better than the best lower one.
    if (e[order] < 0.99f * e[best]) best = order;
  }
  return best;
}

std::optional<double> CellSpectrumTile::Predict(int offset, double tow, int order) const {
  if (!Observed(offset)) return std::nullopt;
  std::vector<double> predicted;
  PredictOrders(CellData(offset), tow, 0.0, 0.0, nullptr, &predicted);
  const int chosen = order < 0 ? BestOrder(offset) : std::min(order, config_.max_order);
  return predicted[static_cast<size_t>(chosen)];
}

double CellSpectrumTile::Mean(int offset) const {
  if (!Observed(offset)) return 0.0;
  const float* cell = CellData(offset);
  return std::max(0.0, static_cast<double>(cell[1]) / cell[0]);
}

std::map<geometry::TileIndex, CellSpectrumTile> BuildCellSpectra(
    const std::map<int, maps::TiledLayer>& person_seconds,
    const std::map<int, maps::TiledLayer>& observed, int slot_minutes,
    const CellPresenceConfig& config) {
  static const maps::Tile kZero{};
  CellPresenceConfig used = config;
  if (!EveryWeekdayObserved(observed, slot_minutes)) {
    used.harmonic_step = static_cast<int>(std::lround(kWeekSeconds / 86400.0));  // daily only
  }
  std::map<geometry::TileIndex, CellSpectrumTile> spectra;
  auto each_slot_tile = [&](auto&& f) {
    for (const auto& [slot, obs_layer] : observed) {
      const auto ps = person_seconds.find(slot);
      const double tow = SlotCentreOfWeek(slot, slot_minutes);
      for (const auto& [t, obs_tile] : obs_layer.tiles()) {
        const maps::Tile* ps_tile = ps == person_seconds.end() ? nullptr : ps->second.FindTile(t);
        f(tow, t, ps_tile ? *ps_tile : kZero, obs_tile);
      }
    }
  };
  each_slot_tile(
      [&](double tow, geometry::TileIndex t, const maps::Tile& ps, const maps::Tile& obs) {
        spectra.try_emplace(t, used).first->second.Add(tow, ps, obs);
      });
  each_slot_tile([&](double tow, geometry::TileIndex t, const maps::Tile& ps,
                     const maps::Tile& obs) { spectra.at(t).ScoreLeftOut(tow, ps, obs); });
  return spectra;
}

}  // namespace cleanmap::planning

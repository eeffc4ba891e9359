#include "planning/planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "common/errors.h"
#include "maps/zone_cells.h"
#include "maps/zone_presence.h"
#include "mapstore/limits.h"
#include "mapstore/map_store.h"

namespace cleanmap::planning {
namespace {

// Seconds of observation per cell after which a slot's figure is considered well backed.
constexpr double kWellObservedSeconds = 600.0;

double ExpectedPeople(const ZoneSlotStats& s, int cell_count) {
  if (s.observed_cells == 0) return 0.0;
  return s.presence_sum * static_cast<double>(cell_count) / s.observed_cells;
}

// The slot histogram as a predictor over samples: weighted mean per slot of the week, and for a
// slot without samples the same time of day on other days (slot_pools.h).
class SlotHistogram {
 public:
  SlotHistogram(const std::vector<PresenceSample>& samples, const maps::SlotScheme& slots,
                const std::vector<bool>& open_slots)
      : slots_(slots), means_(slots.slot_minutes(), open_slots) {
    for (const auto& s : samples) means_.Add(slots.SlotAt(s.t), s.weight * s.value, s.weight);
  }
  double operator()(double t) const {
    const auto estimate = means_.At(slots_.SlotAt(t));
    return estimate ? estimate->value : 0.0;
  }
  bool Open(double t) const { return means_.Open(slots_.SlotAt(t)); }

 private:
  const maps::SlotScheme& slots_;
  PooledSlotMean means_;
};

constexpr size_t kMinTestSamples = 4;

// The zone cells' presence (person-seconds over observed seconds) of one slot layer pair.
void AddSums(const maps::ZonePresenceSums& sums, ZoneSlotStats* s) {
  s->observed_cells += sums.observed_cells;
  s->observed_seconds_sum += sums.observed_seconds;
  s->presence_sum += sums.presence;
}

void AddPresence(const std::vector<geometry::CellIndex>& cells, const maps::TiledLayer& observed,
                 const maps::TiledLayer& person_seconds, ZoneSlotStats* s) {
  maps::ZonePresenceSums sums;
  maps::AddZonePresence(cells, observed, person_seconds, &sums);
  AddSums(sums, s);
}

// Person-seconds expected in the zone over [a, b) (one slot), nullopt if the chosen model has
// nothing to say (histogram, slot never observed). A spectral model is integrated in steps of at
// most 10 minutes.
std::optional<double> ExpectedPersonSeconds(const ZoneModel& zone, int slot, double a, double b) {
  if (zone.presence_model == PresenceModel::kHistogram) {
    const auto people = zone.ExpectedPeopleAt(slot, a);
    if (!people) return std::nullopt;
    return *people * (b - a);
  }
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a) / 600.0)));
  const double h = (b - a) / steps;
  double sum = 0.0;
  for (int k = 0; k < steps; ++k) sum += *zone.ExpectedPeopleAt(slot, a + (k + 0.5) * h) * h;
  return sum;
}

}  // namespace

const char* ToString(PresenceModel model) {
  switch (model) {
    case PresenceModel::kStatic:
      return "static";
    case PresenceModel::kFremen:
      return "fremen";
    case PresenceModel::kHistogram:
      break;
  }
  return "histogram";
}

PresenceModelScores ScorePresenceModels(const std::vector<PresenceSample>& train,
                                        const std::vector<PresenceSample>& test,
                                        const maps::SlotScheme& slots, const FremenConfig& fremen,
                                        const std::vector<bool>& open_slots) {
  PresenceModelScores scores;
  scores.train_samples = train.size();
  scores.test_samples = test.size();
  FremenModel flat(fremen);
  flat.Add(train);
  scores.static_mean = Evaluate([&](double t) { return flat.Predict(t); }, test);
  const SlotHistogram histogram(train, slots, open_slots);
  scores.histogram = Evaluate(histogram, test);
  const FremenModel model = FitFremen(OpenSamples(train, slots, open_slots), fremen);
  scores.fremen_order = model.order();
  scores.fremen =
      Evaluate([&](double t) { return histogram.Open(t) ? model.Predict(t) : histogram(t); }, test);
  return scores;
}

std::vector<PresenceSample> OpenSamples(const std::vector<PresenceSample>& samples,
                                        const maps::SlotScheme& slots,
                                        const std::vector<bool>& open_slots) {
  if (open_slots.empty()) return samples;
  std::vector<PresenceSample> open;
  for (const PresenceSample& s : samples) {
    if (SlotOpen(open_slots, slots.SlotAt(s.t))) open.push_back(s);
  }
  return open;
}

std::optional<double> ZoneModel::ExpectedPeopleAt(int slot, double t) const {
  // While the site is closed, what was seen while closed: every model learnt the open hours only.
  if (!pooled_people.Open(slot)) return pooled_people.At(slot)->value;
  switch (presence_model) {
    case PresenceModel::kFremen:
      return fremen.Predict(t);
    case PresenceModel::kStatic:
      return fremen.mean();
    case PresenceModel::kHistogram:
      break;
  }
  const ZoneSlotStats& s = by_slot[static_cast<size_t>(slot)];
  if (s.observed_cells > 0) return ExpectedPeople(s, cell_count);
  const auto pooled = pooled_people.PooledAt(slot);
  if (!pooled || pooled->pool == SlotPool::kAll) return std::nullopt;
  return pooled->value;
}

const ZoneModel* SiteModel::FindZone(const std::string& name) const {
  for (const ZoneModel& z : zones) {
    if (z.zone.name == name) return &z;
  }
  return nullptr;
}

namespace {

using SlotLayers = std::map<int, maps::TiledLayer>;

// The stored layers a site model is made from, read once for the tiles the zones cover.
struct SiteLayers {
  SlotLayers person_seconds, observed, dirt_observed, dirt_dirty;
  // Per zone: each mission's share per slot (mapstore::MapStore::ReadZoneSums).
  std::map<std::string, std::vector<mapstore::MissionZoneSums>> zone_sums;
  // Where in absolute time each (mission, slot) sample lies: the middle of the mission's time in
  // that slot.
  std::map<std::pair<std::string, int>, double> sample_time;
};

const maps::TiledLayer& LayerOrEmpty(const SlotLayers& layers, int slot) {
  static const maps::TiledLayer kEmpty;
  const auto it = layers.find(slot);
  return it == layers.end() ? kEmpty : it->second;
}

// The site's zones with their cells; returns the tile range they cover (lo > hi: none).
std::pair<geometry::TileIndex, geometry::TileIndex> LoadZones(
    mapstore::MapStore& store, SiteModel& model,
    std::vector<std::vector<geometry::CellIndex>>* zone_cells) {
  const geometry::GridGeometry geometry(model.site.cell_size);
  geometry::TileIndex lo{std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::max()};
  geometry::TileIndex hi{std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::min()};
  for (maps::Zone& zone : store.ListZones(model.site.id)) {
    ZoneModel zm;
    zone_cells->push_back(maps::ZoneCells(zone.polygon, geometry));
    for (const geometry::CellIndex& c : zone_cells->back()) {
      const geometry::TileIndex t = geometry::GridGeometry::TileOf(c);
      lo = {std::min(lo.ti, t.ti), std::min(lo.tj, t.tj)};
      hi = {std::max(hi.ti, t.ti), std::max(hi.tj, t.tj)};
    }
    zm.area_m2 = maps::PolygonArea(zone.polygon);
    zm.cell_count = static_cast<int>(zone_cells->back().size());
    zm.zone = std::move(zone);
    zm.by_slot.resize(static_cast<size_t>(model.slots.slot_count()));
    model.zones.push_back(std::move(zm));
  }
  return {lo, hi};
}

SiteLayers ReadSiteLayers(mapstore::MapStore& store, const SiteModel& model, geometry::TileIndex lo,
                          geometry::TileIndex hi) {
  const std::string& site_id = model.site.id;
  using maps::StoredLayer;
  SiteLayers l;
  l.zone_sums = store.ReadZoneSums(site_id);
  for (const maps::Mission& m : store.ListMissions(site_id)) {
    if (!m.start_t || !m.end_t || !(*m.end_t > *m.start_t)) continue;
    std::map<int, std::pair<double, double>> spans;  // slot -> (weighted time sum, length)
    model.slots.ForEachPiece(*m.start_t, *m.end_t, [&](int slot, double a, double b) {
      auto& span = spans[slot];
      span.first += 0.5 * (a + b) * (b - a);
      span.second += b - a;
    });
    for (const auto& [slot, span] : spans) {
      if (span.second > 0) l.sample_time[{m.id, slot}] = span.first / span.second;
    }
  }
  l.person_seconds = store.ReadSlotLayers(site_id, StoredLayer::kPersonSeconds, lo, hi);
  l.observed = store.ReadSlotLayers(site_id, StoredLayer::kObservedSeconds, lo, hi);
  l.dirt_observed = store.ReadSlotLayers(site_id, StoredLayer::kDirtObserved, lo, hi);
  l.dirt_dirty = store.ReadSlotLayers(site_id, StoredLayer::kDirtDirty, lo, hi);
  return l;
}

// Dirt per slot, and pooled over the week per cell.
void AddZoneDirt(const std::vector<geometry::CellIndex>& cells, const SiteLayers& layers,
                 int slot_count, ZoneModel& zm) {
  std::vector<double> pooled_observed(cells.size(), 0.0), pooled_dirty(cells.size(), 0.0);
  for (const auto& [slot, seen_layer] : layers.dirt_observed) {
    if (slot < 0 || slot >= slot_count) continue;
    const maps::TiledLayer& dirty_layer = LayerOrEmpty(layers.dirt_dirty, slot);
    ZoneSlotStats& s = zm.by_slot[static_cast<size_t>(slot)];
    for (size_t k = 0; k < cells.size(); ++k) {
      const double seen = seen_layer.Get(cells[k]);
      if (!(seen > 0.0)) continue;
      const double dirty = dirty_layer.Get(cells[k]);
      ++s.dirt_observed_cells;
      s.dirt_frequency_sum += dirty / seen;
      pooled_observed[k] += seen;
      pooled_dirty[k] += dirty;
    }
  }
  for (size_t k = 0; k < cells.size(); ++k) {
    if (pooled_observed[k] > 0.0) {
      ++zm.dirt_all_slots.dirt_observed_cells;
      zm.dirt_all_slots.dirt_frequency_sum += pooled_dirty[k] / pooled_observed[k];
    }
  }
}

// One presence sample per mission and slot, in time order.
void AddZoneSamples(const SiteLayers& layers, ZoneModel& zm) {
  const auto zone = layers.zone_sums.find(zm.zone.name);
  if (zone == layers.zone_sums.end() || zm.cell_count == 0) return;
  for (const mapstore::MissionZoneSums& row : zone->second) {
    const auto when = layers.sample_time.find({row.mission_id, row.slot});
    if (when == layers.sample_time.end() || row.sums.observed_cells == 0) continue;
    ZoneSlotStats s;
    AddSums(row.sums, &s);
    zm.samples.push_back(
        {when->second, ExpectedPeople(s, zm.cell_count), s.observed_seconds_sum / zm.cell_count});
  }
  std::sort(zm.samples.begin(), zm.samples.end(),
            [](const PresenceSample& a, const PresenceSample& b) { return a.t < b.t; });
}

// The models scored on the latest quarter of the samples. The histogram stays unless another
// model is clearly better (5 %): it is the one whose figures can be traced back to observed cells.
void ChoosePresenceModel(const maps::SlotScheme& slots, const std::vector<bool>& open_slots,
                         ZoneModel& zm) {
  const size_t split = zm.samples.size() - zm.samples.size() / 4;
  if (zm.samples.size() - split >= kMinTestSamples) {
    const std::vector<PresenceSample> train(
        zm.samples.begin(), zm.samples.begin() + static_cast<std::ptrdiff_t>(split));
    const std::vector<PresenceSample> test(zm.samples.begin() + static_cast<std::ptrdiff_t>(split),
                                           zm.samples.end());
    zm.scores = ScorePresenceModels(train, test, slots, FremenConfig{}, open_slots);
    const double h = zm.scores.histogram.rmse;
    if (zm.scores.fremen.rmse < 0.95 * h && zm.scores.fremen.rmse <= zm.scores.static_mean.rmse) {
      zm.presence_model = PresenceModel::kFremen;
    } else if (zm.scores.static_mean.rmse < 0.95 * h) {
      zm.presence_model = PresenceModel::kStatic;
    }
  }
  zm.fremen = FitFremen(OpenSamples(zm.samples, slots, open_slots), FremenConfig{});
}

void FillZone(const std::vector<geometry::CellIndex>& cells, const SiteLayers& layers,
              const maps::SlotScheme& slots, const std::vector<bool>& open_slots, ZoneModel& zm) {
  for (const auto& [slot, obs_layer] : layers.observed) {
    if (slot < 0 || slot >= slots.slot_count()) continue;
    AddPresence(cells, obs_layer, LayerOrEmpty(layers.person_seconds, slot),
                &zm.by_slot[static_cast<size_t>(slot)]);
  }
  AddZoneDirt(cells, layers, slots.slot_count(), zm);
  int observed_slots = 0;
  zm.pooled_people = PooledSlotMean(slots.slot_minutes(), open_slots);
  for (size_t slot = 0; slot < zm.by_slot.size(); ++slot) {
    const ZoneSlotStats& s = zm.by_slot[slot];
    if (s.observed_cells == 0) continue;
    const double people = ExpectedPeople(s, zm.cell_count);
    const double weight = s.observed_seconds_sum / std::max(1, zm.cell_count);
    zm.pooled_people.Add(static_cast<int>(slot), people * weight, weight);
    if (!zm.pooled_people.Open(static_cast<int>(slot))) continue;  // the prior is of open hours
    zm.prior_people += people;
    ++observed_slots;
  }
  if (observed_slots > 0) zm.prior_people /= observed_slots;
  AddZoneSamples(layers, zm);
  ChoosePresenceModel(slots, open_slots, zm);
}

}  // namespace

SiteModel BuildSiteModel(mapstore::MapStore& store, const std::string& site_id) {
  SiteModel model;
  model.data_version = store.DataVersion(site_id);  // first: a later change only makes us older
  model.site = store.GetSite(site_id);
  model.slots = maps::SlotScheme(model.site.timezone, model.site.slot_minutes);
  model.open_slots = OpenSlots(model.site);
  std::vector<std::vector<geometry::CellIndex>> zone_cells;
  const auto [lo, hi] = LoadZones(store, model, &zone_cells);
  if (model.zones.empty() || lo.ti > hi.ti) return model;
  const SiteLayers layers = ReadSiteLayers(store, model, lo, hi);
  for (size_t z = 0; z < model.zones.size(); ++z) {
    FillZone(zone_cells[z], layers, model.slots, model.open_slots, model.zones[z]);
  }
  return model;
}

std::vector<ZonePresenceEvaluation> EvaluatePresenceModels(const SiteModel& model,
                                                           double holdout_from) {
  std::vector<ZonePresenceEvaluation> out;
  for (const ZoneModel& zone : model.zones) {
    std::vector<PresenceSample> train, test;
    for (const PresenceSample& s : zone.samples) (s.t < holdout_from ? train : test).push_back(s);
    if (train.empty() || test.empty()) continue;
    out.push_back({zone.zone.name, ScorePresenceModels(train, test, model.slots, FremenConfig{},
                                                       model.open_slots)});
  }
  return out;
}

CleaningWindow EvaluateWindow(const SiteModel& model, const ZoneModel& zone, double start,
                              double end) {
  const double duration = end - start;
  CleaningWindow w;
  w.start = start;
  w.end = end;
  double observed_time = 0.0, observed_seconds_weighted = 0.0, confidence = 0.0;
  w.model = zone.presence_model;
  model.slots.ForEachPiece(w.start, w.end, [&](int slot, double a, double b) {
    const ZoneSlotStats& s = zone.by_slot[static_cast<size_t>(slot)];
    const double len = b - a;
    const auto person_seconds = ExpectedPersonSeconds(zone, slot, a, b);
    w.expected_person_seconds += person_seconds.value_or(zone.prior_people * len);
    if (s.observed_cells == 0) {  // no observation behind this piece: no confidence from it
      w.assumed_seconds += len;
      if (zone.presence_model == PresenceModel::kHistogram && person_seconds)
        w.pooled_seconds += len;
      return;
    }
    if (zone.cell_count > 0) {
      const double fraction = static_cast<double>(s.observed_cells) / zone.cell_count;
      const double per_cell = s.observed_seconds_sum / s.observed_cells;
      w.observed_fraction += fraction * len;
      observed_time += len;
      observed_seconds_weighted += per_cell * len;
      confidence += len * fraction * (1.0 - std::exp(-per_cell / kWellObservedSeconds));
    }
  });
  w.observed_fraction /= duration;
  w.expected_people = w.expected_person_seconds / duration;
  w.observed_seconds_per_cell = observed_time > 0 ? observed_seconds_weighted / observed_time : 0;
  w.confidence = confidence / duration;
  w.has_data = observed_time > 0.0;
  return w;
}

std::vector<CleaningWindow> WhenToClean(const SiteModel& model, const CleaningWindowQuery& q) {
  if (!(q.duration_s >= 60.0 && q.duration_s <= 86400.0)) {
    throw InvalidInput("duration must be between 1 minute and 24 hours");
  }
  if (!(q.step_s >= 60.0)) throw InvalidInput("step must be at least 1 minute");
  if (!mapstore::ValidInstant(q.from) || !mapstore::ValidInstant(q.to)) {
    throw InvalidInput("the window must lie within the years 1970-9999");
  }
  if ((q.to - q.from) / q.step_s > 20000) {
    throw InvalidInput("the window holds more than 20,000 candidate starts; use a longer step");
  }
  if (!(q.to > q.from)) throw InvalidInput("the window must end after it starts");
  if (q.to - q.from > 14 * 86400.0) throw InvalidInput("the window may span at most 14 days");
  if (q.to - q.from < q.duration_s) {
    throw InvalidInput("the window is shorter than the cleaning duration");
  }
  const ZoneModel* zone = model.FindZone(q.zone);
  if (zone == nullptr)
    throw NotFound("no zone '" + q.zone + "' at site '" + model.site.id + "'", "zone-not-found");

  std::vector<CleaningWindow> windows;
  for (double start = q.from; start + q.duration_s <= q.to + 1e-6; start += q.step_s) {
    windows.push_back(EvaluateWindow(model, *zone, start, start + q.duration_s));
  }
  std::stable_sort(windows.begin(), windows.end(),
                   [](const CleaningWindow& a, const CleaningWindow& b) {
                     if (a.expected_person_seconds != b.expected_person_seconds) {
                       return a.expected_person_seconds < b.expected_person_seconds;
                     }
                     if (a.confidence != b.confidence) return a.confidence > b.confidence;
                     return a.start < b.start;
                   });
  if (windows.size() > q.limit) windows.resize(q.limit);
  return windows;
}

std::vector<ZoneAdvice> WhereToClean(const SiteModel& model, double at, double duration_s,
                                     const CleaningRules& rules) {
  if (!(duration_s >= 60.0 && duration_s <= 86400.0)) {
    throw InvalidInput("duration must be between 1 minute and 24 hours");
  }
  if (!mapstore::ValidInstant(at))
    throw InvalidInput("the time must lie within the years 1970-9999");
  std::vector<ZoneAdvice> advice;
  for (const ZoneModel& zone : model.zones) {
    ZoneAdvice a;
    a.zone = zone.zone.name;
    a.model = zone.presence_model;
    double dirt_time = 0.0, dirt_weighted = 0.0;
    model.slots.ForEachPiece(at, at + duration_s, [&](int slot, double t0, double t1) {
      const ZoneSlotStats& s = zone.by_slot[static_cast<size_t>(slot)];
      const double len = t1 - t0;
      a.expected_people +=
          ExpectedPersonSeconds(zone, slot, t0, t1).value_or(zone.prior_people * len) / duration_s;
      if (zone.cell_count > 0) {
        a.observed_fraction += len / duration_s * s.observed_cells / zone.cell_count;
      }
      if (s.dirt_observed_cells > 0) {
        dirt_weighted += len * s.dirt_frequency_sum / s.dirt_observed_cells;
        dirt_time += len;
      }
    });
    if (dirt_time > 0.0) {
      a.dirt_known = true;
      a.dirty_fraction = dirt_weighted / dirt_time;
    } else if (zone.dirt_all_slots.dirt_observed_cells > 0) {
      a.dirt_known = true;
      a.dirt_from_whole_week = true;
      a.dirty_fraction =
          zone.dirt_all_slots.dirt_frequency_sum / zone.dirt_all_slots.dirt_observed_cells;
    }
    a.expected_dirty_m2 = a.dirty_fraction * zone.area_m2;
    a.score = a.expected_dirty_m2 / (1.0 + a.expected_people);
    char buf[512];
    if (!a.dirt_known) {
      std::snprintf(buf, sizeof buf,
                    "no dirt observations in this zone yet; %.2f people expected (%.0f%% of the "
                    "zone observed)",
                    a.expected_people, 100.0 * a.observed_fraction);
    } else {
      std::snprintf(buf, sizeof buf,
                    "%.0f%% of the floor (%.1f m2) found dirty %s; %.2f people expected (%.0f%% of "
                    "the zone observed)",
                    100.0 * a.dirty_fraction, a.expected_dirty_m2,
                    a.dirt_from_whole_week ? "over the week" : "at this time of the week",
                    a.expected_people, 100.0 * a.observed_fraction);
    }
    a.wet = a.expected_people <= rules.wet_max_people;
    std::snprintf(buf + std::strlen(buf), sizeof buf - std::strlen(buf),
                  a.wet ? "; wet scrubbing: at most %.2f people expected"
                        : "; dry only: more than %.2f people expected, a wet floor would be a slip "
                          "hazard",
                  rules.wet_max_people);
    a.reason = buf;
    advice.push_back(std::move(a));
  }
  std::stable_sort(advice.begin(), advice.end(), [](const ZoneAdvice& x, const ZoneAdvice& y) {
    if (x.dirt_known != y.dirt_known) return x.dirt_known;
    return x.score > y.score;
  });
  return advice;
}

}  // namespace cleanmap::planning

#include "planning/planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "common/errors.h"
#include "maps/presence_moments.h"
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
      return static_people;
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

// What a site model is made from, all kept per zone by the store: nothing here grows with the
// number of missions but the samples, read only when asked for.
struct SiteSums {
  // Per zone: its share of each slot's aggregates (mapstore::MapStore::ReadZoneSlotSums).
  std::map<std::string, std::map<int, maps::ZoneSlotSums>> slot_sums;
  // Per zone: the sums its presence models are fitted from (mapstore::MapStore::ReadZoneMoments).
  std::map<std::string, maps::PresenceMoments> moments;
  // Per zone, when asked for: each mission's share per slot (mapstore::MapStore::ReadZoneSums).
  std::map<std::string, std::vector<mapstore::MissionZoneSums>> zone_sums;
};

// The site's zones with their cell counts.
void LoadZones(mapstore::MapStore& store, SiteModel& model) {
  const geometry::GridGeometry geometry(model.site.cell_size);
  for (maps::Zone& zone : store.ListZones(model.site.id)) {
    ZoneModel zm;
    zm.area_m2 = maps::PolygonArea(zone.polygon);
    zm.cell_count = static_cast<int>(maps::ZoneCells(zone.polygon, geometry).size());
    zm.zone = std::move(zone);
    zm.by_slot.resize(static_cast<size_t>(model.slots.slot_count()));
    model.zones.push_back(std::move(zm));
  }
}

SiteSums ReadSiteSums(mapstore::MapStore& store, const std::string& site_id, ZoneSamples samples) {
  SiteSums sums;
  sums.slot_sums = store.ReadZoneSlotSums(site_id);
  sums.moments = store.ReadZoneMoments(site_id);
  if (samples == ZoneSamples::kIncluded) sums.zone_sums = store.ReadZoneSums(site_id);
  return sums;
}

// The zone's per-slot figures and its dirt over the whole week.
void AddSlotSums(const std::map<int, maps::ZoneSlotSums>& slot_sums, ZoneModel& zm) {
  for (const auto& [slot, sums] : slot_sums) {
    ZoneSlotStats* s = nullptr;
    if (slot == maps::kWholeWeekSlot) {
      s = &zm.dirt_all_slots;
    } else if (slot >= 0 && static_cast<size_t>(slot) < zm.by_slot.size()) {
      s = &zm.by_slot[static_cast<size_t>(slot)];
    } else {
      continue;
    }
    if (slot != maps::kWholeWeekSlot) AddSums(sums.presence, s);
    s->dirt_observed_cells += sums.dirt_observed_cells;
    s->dirt_frequency_sum += sums.dirt_frequency;
  }
}

// One presence sample per mission and slot, in time order.
void AddZoneSamples(const SiteSums& site_sums, ZoneModel& zm) {
  const auto zone = site_sums.zone_sums.find(zm.zone.name);
  if (zone == site_sums.zone_sums.end() || zm.cell_count == 0) return;
  for (const mapstore::MissionZoneSums& row : zone->second) {
    const maps::ZonePresenceSample s = maps::SampleOf(row.sums, zm.cell_count, row.slot, row.t);
    if (s.weight > 0) zm.samples.push_back({s.t, s.value, s.weight});
  }
  std::sort(zm.samples.begin(), zm.samples.end(),
            [](const PresenceSample& a, const PresenceSample& b) { return a.t < b.t; });
}

// FreMEn's sums of one stored fold.
FremenNormalEquations EquationsOf(const maps::PresenceMoments::Fold& f) {
  using Moments = maps::PresenceMoments;
  static_assert(FremenConfig{}.harmonics == Moments::kHarmonics);
  FremenNormalEquations eq(Moments::kHarmonics);
  for (int r = 0; r < Moments::kFeatures; ++r) {
    eq.rhs(r) = f.rhs[static_cast<size_t>(r)];
    for (int c = r; c < Moments::kFeatures; ++c) {
      eq.gram(r, c) = eq.gram(c, r) = f.gram[Moments::GramIndex(r, c)];
    }
  }
  eq.yy = f.open_yy;
  eq.samples = f.open_samples;
  eq.weekday_weight = f.open_weekday_w;
  return eq;
}

// Weights below this are what rounding leaves of samples taken out.
constexpr double kNoWeight = 1e-6;

// Squared errors over one fold's samples of the slot histogram and the static mean fitted on the
// other folds, from the slot sums alone.
struct SlotModelErrors {
  double histogram = 0.0, histogram_closed = 0.0, static_mean = 0.0, weight = 0.0, samples = 0.0;
};

SlotModelErrors ScoreSlotModels(const maps::PresenceMoments& m, int test,
                                const maps::SlotScheme& slots, const std::vector<bool>& open) {
  PooledSlotMean histogram(slots.slot_minutes(), open);
  double train_w = 0.0, train_wy = 0.0;
  for (int slot = 0; slot < m.slot_count(); ++slot) {
    double w = 0.0, wy = 0.0;
    for (int f = 0; f < maps::PresenceMoments::kFolds; ++f) {
      if (f == test) continue;
      w += m.fold(f).slot_w[static_cast<size_t>(slot)];
      wy += m.fold(f).slot_wy[static_cast<size_t>(slot)];
    }
    if (!(w > kNoWeight)) continue;
    histogram.Add(slot, wy, w);
    train_w += w;
    train_wy += wy;
  }
  SlotModelErrors e;
  if (!(train_w > kNoWeight)) return e;
  const double mean = train_wy / train_w;
  const maps::PresenceMoments::Fold& fold = m.fold(test);
  auto squared = [&](size_t slot, double p) {
    return std::max(0.0,
                    fold.slot_wyy[slot] - 2 * p * fold.slot_wy[slot] + p * p * fold.slot_w[slot]);
  };
  for (int slot = 0; slot < m.slot_count(); ++slot) {
    const auto s = static_cast<size_t>(slot);
    if (!(fold.slot_w[s] > kNoWeight)) continue;
    const auto estimate = histogram.At(slot);
    const double h = squared(s, estimate ? estimate->value : 0.0);
    e.histogram += h;
    if (!SlotOpen(open, slot)) e.histogram_closed += h;
    e.static_mean += squared(s, mean);
    e.weight += fold.slot_w[s];
    e.samples += fold.slot_samples[s];
  }
  return e;
}

// The weighted mean of all the zone's samples, open hours or not.
double StaticMean(const maps::PresenceMoments& m) {
  double w = 0.0, wy = 0.0;
  for (int f = 0; f < maps::PresenceMoments::kFolds; ++f) {
    for (size_t slot = 0; slot < m.fold(f).slot_w.size(); ++slot) {
      w += m.fold(f).slot_w[slot];
      wy += m.fold(f).slot_wy[slot];
    }
  }
  return w > kNoWeight ? wy / w : 0.0;
}

PredictionError RootMeanSquare(double squared_error, double weight, double samples) {
  PredictionError e;
  e.mae = std::numeric_limits<double>::quiet_NaN();  // sums of squares cannot give it
  e.rmse = weight > 0 ? std::sqrt(squared_error / weight) : 0.0;
  e.samples = static_cast<size_t>(std::lround(samples));
  return e;
}

// The models scored by cross-validation over the moments' folds (each fold predicted by the
// models fitted on the others). The histogram stays unless another model is clearly better
// (5 %): it is the one whose figures can be traced back to observed cells.
void ChoosePresenceModel(const maps::PresenceMoments& m, const maps::SlotScheme& slots,
                         const std::vector<bool>& open_slots, ZoneModel& zm) {
  std::vector<FremenNormalEquations> folds;
  FremenNormalEquations all(maps::PresenceMoments::kHarmonics);
  for (int f = 0; f < maps::PresenceMoments::kFolds; ++f) {
    folds.push_back(EquationsOf(m.fold(f)));
    all += folds.back();
  }
  const FremenConfig config = SupportedConfig(FremenConfig{}, all);
  const FremenCrossValidation cv = CrossValidateOrder(folds, config);
  zm.fremen = FitPath(all, config)[static_cast<size_t>(cv.order)];
  // Every model is scored on the same folds: those FreMEn could be scored on, when any.
  const bool any_scored = cv.scored_weight > 0;
  SlotModelErrors total;
  for (int f = 0; f < maps::PresenceMoments::kFolds; ++f) {
    if (any_scored && !cv.scored[static_cast<size_t>(f)]) continue;
    const SlotModelErrors e = ScoreSlotModels(m, f, slots, open_slots);
    total.histogram += e.histogram;
    total.histogram_closed += e.histogram_closed;
    total.static_mean += e.static_mean;
    total.weight += e.weight;
    total.samples += e.samples;
  }
  zm.static_people = StaticMean(m);
  PresenceModelScores& scores = zm.scores;
  scores.train_samples = scores.test_samples = static_cast<size_t>(std::lround(total.samples));
  scores.static_mean = RootMeanSquare(total.static_mean, total.weight, total.samples);
  scores.histogram = RootMeanSquare(total.histogram, total.weight, total.samples);
  scores.fremen =
      RootMeanSquare(cv.squared_error[static_cast<size_t>(cv.order)] + total.histogram_closed,
                     total.weight, total.samples);
  scores.fremen_order = cv.order;
  if (total.samples < kMinTestSamples || !(cv.scored_weight > 0)) return;
  const double h = scores.histogram.rmse;
  if (scores.fremen.rmse < 0.95 * h && scores.fremen.rmse <= scores.static_mean.rmse) {
    zm.presence_model = PresenceModel::kFremen;
  } else if (scores.static_mean.rmse < 0.95 * h) {
    zm.presence_model = PresenceModel::kStatic;
  }
}

void FillZone(const SiteSums& site_sums, const maps::SlotScheme& slots,
              const std::vector<bool>& open_slots, ZoneModel& zm) {
  const auto slot_sums = site_sums.slot_sums.find(zm.zone.name);
  if (slot_sums != site_sums.slot_sums.end()) AddSlotSums(slot_sums->second, zm);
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
  AddZoneSamples(site_sums, zm);
  const auto moments = site_sums.moments.find(zm.zone.name);
  if (moments != site_sums.moments.end() && zm.cell_count > 0) {
    ChoosePresenceModel(moments->second, slots, open_slots, zm);
  }
}

}  // namespace

SiteModel BuildSiteModel(mapstore::MapStore& store, const std::string& site_id,
                         ZoneSamples samples) {
  SiteModel model;
  model.data_version = store.DataVersion(site_id);  // first: a later change only makes us older
  model.site = store.GetSite(site_id);
  model.slots = maps::SlotScheme(model.site.timezone, model.site.slot_minutes);
  model.open_slots = OpenSlots(model.site);
  LoadZones(store, model);
  if (model.zones.empty()) return model;
  const SiteSums sums = ReadSiteSums(store, site_id, samples);
  for (ZoneModel& zone : model.zones) FillZone(sums, model.slots, model.open_slots, zone);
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

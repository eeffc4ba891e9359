// When and where to clean, from the site's per-slot layers.
//
// A SiteModel condenses, for each zone and slot of the week, how many people are expected in the
// zone and how well the robot has observed it; it is built once per data version of the site and
// then answers queries in microseconds. Expected people in a zone for a slot is the sum of the
// presence of its observed cells, scaled up to the whole zone by the observed fraction (people are
// assumed as dense in the unobserved part as in the observed part). A slot the robot never
// observed the zone in is not taken as empty: it gets the zone's mean over its observed slots
// (the prior), and how much of a figure rests on observation travels with it.
//
// Besides that slot histogram, each zone has a FreMEn model (fremen.h) of its expected people
// over absolute time, learnt from one sample per mission and slot; the model that predicts the
// zone's samples best when cross-validated over days (maps/presence_moments.h) answers its
// queries. Both are fitted from sums kept with the missions, so building a model costs the same
// after 3 missions as after 3,000.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "geometry/grid_geometry.h"
#include "maps/time_slots.h"
#include "mapstore/map_store.h"
#include "mapstore/types.h"
#include "planning/fremen.h"
#include "planning/slot_pools.h"

namespace cleanmap::planning {

struct ZoneSlotStats {
  double presence_sum = 0.0;          // sum over observed zone cells of expected people
  int observed_cells = 0;             // zone cells with observed_seconds > 0
  double observed_seconds_sum = 0.0;  // summed over the observed zone cells
  int dirt_observed_cells = 0;        // zone cells some mission saw the floor of
  double dirt_frequency_sum = 0.0;    // sum over those cells of dirty / observed missions
};

enum class PresenceModel { kStatic, kHistogram, kFremen };
const char* ToString(PresenceModel model);

struct PresenceModelScores {
  PredictionError static_mean, histogram, fremen;  // on the held-out samples
  size_t train_samples = 0, test_samples = 0;
  int fremen_order = 0;
};

// Trains the three models on `train` and scores them on `test`: the static mean, the slot
// histogram (weighted mean per slot of the week; slots without training samples get the mean)
// and FreMEn. With the site's open slots (SiteModel::open_slots; empty when not known), the
// histogram pools open and closed slots apart (slot_pools.h) and FreMEn learns the open hours
// only, taking the histogram's figure while closed; the static mean stays the plain mean of all
// of `train`, the reference the others are measured against.
PresenceModelScores ScorePresenceModels(const std::vector<PresenceSample>& train,
                                        const std::vector<PresenceSample>& test,
                                        const maps::SlotScheme& slots, const FremenConfig& fremen,
                                        const std::vector<bool>& open_slots = {});
// The samples in open slots (all of them when open_slots is empty).
std::vector<PresenceSample> OpenSamples(const std::vector<PresenceSample>& samples,
                                        const maps::SlotScheme& slots,
                                        const std::vector<bool>& open_slots);

struct ZoneModel {
  maps::Zone zone;
  double area_m2 = 0.0;
  int cell_count = 0;
  std::vector<ZoneSlotStats> by_slot;  // one per slot of the week
  ZoneSlotStats dirt_all_slots;        // dirt pooled over the whole week (fallback)
  double prior_people = 0.0;           // mean expected people over the observed slots
  // Expected people per slot, weighted by observed seconds per cell, with the fallbacks of
  // slot_pools.h for slots never observed.
  PooledSlotMean pooled_people{60};
  // Expected people in the zone per mission and slot it observed: t is the middle of the
  // mission's time in the slot, weight the observed seconds per zone cell. Only with
  // ZoneSamples::kIncluded.
  std::vector<PresenceSample> samples;
  FremenModel fremen;          // on all samples
  double static_people = 0.0;  // the static model: the weighted mean of all samples
  PresenceModel presence_model = PresenceModel::kHistogram;
  // How the choice was made: cross-validated over the zone's day folds
  // (maps/presence_moments.h), root mean square errors only.
  PresenceModelScores scores;

  // Expected people at t (in slot `slot`) by the chosen model. The histogram answers a slot never
  // observed from the same time of day on other days; nullopt when no day was observed then
  // either (the caller uses the prior). While the site is closed, the closed slots' figure
  // (slot_pools.h), whatever the model.
  std::optional<double> ExpectedPeopleAt(int slot, double t) const;
};

struct SiteModel {
  maps::Site site;
  maps::SlotScheme slots{"UTC", 60};
  std::vector<bool> open_slots;  // per slot, from the site's opening hours; empty: not known
  int64_t data_version = 0;
  std::vector<ZoneModel> zones;

  const ZoneModel* FindZone(const std::string& name) const;
};

// Whether a site model keeps each zone's samples (ZoneModel::samples): only evaluation needs
// them, and reading them costs a row per mission and slot.
enum class ZoneSamples { kLeftOut, kIncluded };

// Reads the site's zones, slot layers and zone moments, none of which grows with the number of
// missions. Throws NotFound for an unknown site.
SiteModel BuildSiteModel(mapstore::MapStore& store, const std::string& site_id,
                         ZoneSamples samples = ZoneSamples::kLeftOut);

// Per zone: the three presence models trained on the samples before `holdout_from` and scored on
// those from it on (`cleanmap eval-presence`). Zones without samples on both sides are left out.
struct ZonePresenceEvaluation {
  std::string zone;
  PresenceModelScores scores;
};
std::vector<ZonePresenceEvaluation> EvaluatePresenceModels(const SiteModel& model,
                                                           double holdout_from);

struct CleaningWindowQuery {
  std::string zone;
  double from = 0.0;         // earliest start (UTC seconds)
  double to = 0.0;           // latest end
  double duration_s = 3600;  // how long the cleaning takes
  double step_s = 900;       // spacing of candidate starts
  size_t limit = 10;         // best candidates returned
};

struct CleaningWindow {
  double start = 0.0;
  double end = 0.0;
  double expected_person_seconds = 0.0;  // people x seconds in the zone during the cleaning
  double assumed_seconds = 0.0;          // of the duration, time with no observation of its slot
  double pooled_seconds = 0.0;     // of assumed_seconds, time figured from other days at that hour
  double expected_people = 0.0;    // mean number of people in the zone meanwhile
  double observed_fraction = 0.0;  // time-weighted share of the zone's cells ever observed
  double observed_seconds_per_cell = 0;  // mean observation behind the figures (per observed cell)
  double confidence = 0.0;               // 0 (no data) .. 1 (well observed)
  bool has_data = false;
  PresenceModel model = PresenceModel::kHistogram;  // what predicted the people
};

// The figures of cleaning `zone` during [start, end).
CleaningWindow EvaluateWindow(const SiteModel& model, const ZoneModel& zone, double start,
                              double end);

// Ranked by expected person-seconds, then by how well observed, then earliest.
// Throws InvalidInput for a bad window and NotFound for an unknown zone.
std::vector<CleaningWindow> WhenToClean(const SiteModel& model, const CleaningWindowQuery& query);

struct ZoneAdvice {
  std::string zone;
  double score = 0.0;           // expected dirty area / (1 + expected people); higher first
  double dirty_fraction = 0.0;  // share of the zone's floor expected dirty
  double expected_dirty_m2 = 0.0;
  double expected_people = 0.0;
  double observed_fraction = 0.0;  // of the zone, for the presence figure
  bool dirt_known = false;
  bool dirt_from_whole_week = false;  // no dirt data for these slots: pooled over the week
  PresenceModel model = PresenceModel::kHistogram;
  bool wet = false;  // wet scrubbing advised (few people expected), else dry
  std::string reason;
};

// How a site wants its floors treated. Wet scrubbing leaves the floor wet for a while: where
// people are expected it is a slip hazard, so it is advised only below `wet_max_people`.
struct CleaningRules {
  double wet_max_people = 0.2;  // expected people in the zone during the cleaning
  // When the robot may clean, per local weekday (0 = Monday), as [begin, end) seconds of the
  // day; a day without windows is closed. Default: all day, every day.
  std::array<std::vector<std::pair<double, double>>, 7> hours = AllDay();
  std::vector<std::pair<double, double>> excluded_daily;  // local [begin, end) every day
  std::vector<std::pair<double, double>> excluded;        // UTC [begin, end) periods

  static std::array<std::vector<std::pair<double, double>>, 7> AllDay() {
    std::array<std::vector<std::pair<double, double>>, 7> a;
    for (auto& day : a) day = {{0.0, 86400.0}};
    return a;
  }
};

// Zones ranked for cleaning during [at, at + duration_s): most expected dirt and fewest
// expected people first; zones without dirt data last. Each says wet or dry by `rules`.
std::vector<ZoneAdvice> WhereToClean(const SiteModel& model, double at, double duration_s,
                                     const CleaningRules& rules = {});

}  // namespace cleanmap::planning

#include "mapstore/planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/errors.h"
#include "mapstore/limits.h"
#include "mapstore/map_store.h"
#include "mapstore/zone_cells.h"

namespace cleanmap::mapstore {
namespace {

// Seconds of observation per cell after which a slot's figure is considered well backed.
constexpr double kWellObservedSeconds = 600.0;

double ExpectedPeople(const ZoneSlotStats& s, int cell_count) {
  if (s.observed_cells == 0) return 0.0;
  return s.presence_sum * static_cast<double>(cell_count) / s.observed_cells;
}

}  // namespace

const ZoneModel* SiteModel::FindZone(const std::string& name) const {
  for (const ZoneModel& z : zones) {
    if (z.zone.name == name) return &z;
  }
  return nullptr;
}

SiteModel BuildSiteModel(MapStore& store, const std::string& site_id) {
  SiteModel model;
  model.data_version = store.DataVersion(site_id);  // first: a later change only makes us older
  model.site = store.GetSite(site_id);
  model.slots = SlotScheme(model.site.timezone, model.site.slot_minutes);
  const GridGeometry geometry(model.site.cell_size);
  std::vector<std::vector<CellIndex>> zone_cells;
  TileIndex lo{std::numeric_limits<int32_t>::max(), std::numeric_limits<int32_t>::max()};
  TileIndex hi{std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::min()};
  for (Zone& zone : store.ListZones(site_id)) {
    ZoneModel zm;
    zone_cells.push_back(ZoneCells(zone.polygon, geometry));
    for (const CellIndex& c : zone_cells.back()) {
      const TileIndex t = GridGeometry::TileOf(c);
      lo = {std::min(lo.ti, t.ti), std::min(lo.tj, t.tj)};
      hi = {std::max(hi.ti, t.ti), std::max(hi.tj, t.tj)};
    }
    zm.area_m2 = PolygonArea(zone.polygon);
    zm.cell_count = static_cast<int>(zone_cells.back().size());
    zm.zone = std::move(zone);
    zm.by_slot.resize(static_cast<size_t>(model.slots.slot_count()));
    model.zones.push_back(std::move(zm));
  }
  if (model.zones.empty() || lo.ti > hi.ti) return model;

  const auto person_seconds = store.ReadSlotLayers(site_id, StoredLayer::kPersonSeconds, lo, hi);
  const auto observed = store.ReadSlotLayers(site_id, StoredLayer::kObservedSeconds, lo, hi);
  const auto dirt_observed = store.ReadSlotLayers(site_id, StoredLayer::kDirtObserved, lo, hi);
  const auto dirt_dirty = store.ReadSlotLayers(site_id, StoredLayer::kDirtDirty, lo, hi);
  static const TiledLayer kEmpty;
  auto layer_of = [](const std::map<int, TiledLayer>& layers, int slot) -> const TiledLayer& {
    const auto it = layers.find(slot);
    return it == layers.end() ? kEmpty : it->second;
  };

  for (size_t z = 0; z < model.zones.size(); ++z) {
    ZoneModel& zm = model.zones[z];
    const auto& cells = zone_cells[z];
    for (const auto& [slot, obs_layer] : observed) {
      if (slot < 0 || slot >= model.slots.slot_count()) continue;
      const TiledLayer& ps_layer = layer_of(person_seconds, slot);
      ZoneSlotStats& s = zm.by_slot[static_cast<size_t>(slot)];
      for (const CellIndex& c : cells) {
        const double obs = obs_layer.Get(c);
        if (!(obs > 0.0)) continue;
        ++s.observed_cells;
        s.observed_seconds_sum += obs;
        s.presence_sum += ps_layer.Get(c) / obs;
      }
    }
    // Dirt: per slot, and pooled over the week per cell.
    std::vector<double> pooled_observed(cells.size(), 0.0), pooled_dirty(cells.size(), 0.0);
    for (const auto& [slot, seen_layer] : dirt_observed) {
      if (slot < 0 || slot >= model.slots.slot_count()) continue;
      const TiledLayer& dirty_layer = layer_of(dirt_dirty, slot);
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
    int observed_slots = 0;
    for (const ZoneSlotStats& s : zm.by_slot) {
      if (s.observed_cells == 0) continue;
      zm.prior_people += ExpectedPeople(s, zm.cell_count);
      ++observed_slots;
    }
    if (observed_slots > 0) zm.prior_people /= observed_slots;
    for (size_t k = 0; k < cells.size(); ++k) {
      if (pooled_observed[k] > 0.0) {
        ++zm.dirt_all_slots.dirt_observed_cells;
        zm.dirt_all_slots.dirt_frequency_sum += pooled_dirty[k] / pooled_observed[k];
      }
    }
  }
  return model;
}

std::vector<CleaningWindow> WhenToClean(const SiteModel& model, const CleaningWindowQuery& q) {
  if (!(q.duration_s >= 60.0 && q.duration_s <= 86400.0)) {
    throw InvalidInput("duration must be between 1 minute and 24 hours");
  }
  if (!(q.step_s >= 60.0)) throw InvalidInput("step must be at least 1 minute");
  if (!ValidInstant(q.from) || !ValidInstant(q.to)) {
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
  if (zone == nullptr) throw NotFound("no zone '" + q.zone + "' at site '" + model.site.id + "'");

  std::vector<CleaningWindow> windows;
  for (double start = q.from; start + q.duration_s <= q.to + 1e-6; start += q.step_s) {
    CleaningWindow w;
    w.start = start;
    w.end = start + q.duration_s;
    double observed_time = 0.0, observed_seconds_weighted = 0.0, confidence = 0.0;
    model.slots.ForEachPiece(w.start, w.end, [&](int slot, double a, double b) {
      const ZoneSlotStats& s = zone->by_slot[static_cast<size_t>(slot)];
      const double len = b - a;
      if (s.observed_cells == 0) {
        w.expected_person_seconds += zone->prior_people * len;
        w.assumed_seconds += len;
        return;
      }
      w.expected_person_seconds += ExpectedPeople(s, zone->cell_count) * len;
      if (zone->cell_count > 0) {
        const double fraction = static_cast<double>(s.observed_cells) / zone->cell_count;
        const double per_cell = s.observed_seconds_sum / s.observed_cells;
        w.observed_fraction += fraction * len;
        observed_time += len;
        observed_seconds_weighted += per_cell * len;
        confidence += len * fraction * (1.0 - std::exp(-per_cell / kWellObservedSeconds));
      }
    });
    w.observed_fraction /= q.duration_s;
    w.expected_people = w.expected_person_seconds / q.duration_s;
    w.observed_seconds_per_cell = observed_time > 0 ? observed_seconds_weighted / observed_time : 0;
    w.confidence = confidence / q.duration_s;
    w.has_data = observed_time > 0.0;
    windows.push_back(w);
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

std::vector<ZoneAdvice> WhereToClean(const SiteModel& model, double at, double duration_s) {
  if (!(duration_s >= 60.0 && duration_s <= 86400.0)) {
    throw InvalidInput("duration must be between 1 minute and 24 hours");
  }
  if (!ValidInstant(at)) throw InvalidInput("the time must lie within the years 1970-9999");
  std::vector<ZoneAdvice> advice;
  for (const ZoneModel& zone : model.zones) {
    ZoneAdvice a;
    a.zone = zone.zone.name;
    double dirt_time = 0.0, dirt_weighted = 0.0;
    model.slots.ForEachPiece(at, at + duration_s, [&](int slot, double t0, double t1) {
      const ZoneSlotStats& s = zone.by_slot[static_cast<size_t>(slot)];
      const double len = t1 - t0;
      const double people =
          s.observed_cells > 0 ? ExpectedPeople(s, zone.cell_count) : zone.prior_people;
      a.expected_people += people * len / duration_s;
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
    char buf[256];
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
    a.reason = buf;
    advice.push_back(std::move(a));
  }
  std::stable_sort(advice.begin(), advice.end(), [](const ZoneAdvice& x, const ZoneAdvice& y) {
    if (x.dirt_known != y.dirt_known) return x.dirt_known;
    return x.score > y.score;
  });
  return advice;
}

}  // namespace cleanmap::mapstore

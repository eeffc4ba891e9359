#include "planning/schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.h"

namespace cleanmap::planning {
namespace {

using Interval = std::pair<double, double>;

// a minus every interval of b (both sorted, disjoint within themselves).
std::vector<Interval> Subtract(std::vector<Interval> a, const std::vector<Interval>& b) {
  for (const Interval& cut : b) {
    std::vector<Interval> next;
    for (const Interval& i : a) {
      if (cut.second <= i.first || cut.first >= i.second) {
        next.push_back(i);
        continue;
      }
      if (cut.first > i.first) next.push_back({i.first, cut.first});
      if (cut.second < i.second) next.push_back({cut.second, i.second});
    }
    a = std::move(next);
  }
  return a;
}

}  // namespace

namespace {

std::vector<const ZoneModel*> ZonesToPlan(const SiteModel& model, const ScheduleRequest& request) {
  std::vector<const ZoneModel*> zones;
  if (request.zones.empty()) {
    for (const ZoneModel& z : model.zones) zones.push_back(&z);
  }
  for (const std::string& name : request.zones) {
    const ZoneModel* z = model.FindZone(name);
    if (z == nullptr)
      throw NotFound("no zone '" + name + "' at site '" + model.site.id + "'", "zone-not-found");
    if (std::find(zones.begin(), zones.end(), z) == zones.end()) zones.push_back(z);
  }
  return zones;
}

// The day's cleaning hours in UTC, less the daily and one-off exclusions.
std::vector<Interval> AllowedIntervals(const std::string& tz, const CleaningRules& rules,
                                       const maps::LocalDate& date) {
  std::vector<Interval> allowed, cuts;
  for (const auto& [a, b] : rules.hours[static_cast<size_t>(date.weekday)]) {
    allowed.push_back({maps::LocalToUtc(tz, date, a), maps::LocalToUtc(tz, date, b)});
  }
  for (const auto& [a, b] : rules.excluded_daily) {
    cuts.push_back({maps::LocalToUtc(tz, date, a), maps::LocalToUtc(tz, date, b)});
  }
  cuts.insert(cuts.end(), rules.excluded.begin(), rules.excluded.end());
  std::sort(allowed.begin(), allowed.end());
  return Subtract(allowed, cuts);
}

// Every window of the zone inside one allowed interval, quietest first.
std::vector<CleaningWindow> CandidateWindows(const SiteModel& model, const ZoneModel& zone,
                                             const std::vector<Interval>& allowed,
                                             const ScheduleRequest& request) {
  std::vector<CleaningWindow> windows;
  for (const Interval& i : allowed) {
    for (double start = i.first; start + request.duration_s <= i.second + 1e-6;
         start += request.step_s) {
      windows.push_back(EvaluateWindow(model, zone, start, start + request.duration_s));
    }
  }
  std::stable_sort(windows.begin(), windows.end(),
                   [](const CleaningWindow& a, const CleaningWindow& b) {
                     return a.expected_person_seconds < b.expected_person_seconds;
                   });
  return windows;
}

bool IsFree(const CleaningWindow& w, const std::vector<Interval>& taken) {
  for (const Interval& t : taken) {
    if (w.start < t.second - 1e-6 && t.first < w.end - 1e-6) return false;
  }
  return true;
}

// The zone's best free window, and its regret: how much worse its best free alternative that
// does not overlap it is (infinite when there is none). Null when nothing is free.
std::pair<const CleaningWindow*, double> BestWithRegret(
    const std::vector<CleaningWindow>& candidates, const std::vector<Interval>& taken) {
  const CleaningWindow* first = nullptr;
  for (const CleaningWindow& w : candidates) {
    if (!IsFree(w, taken)) continue;
    if (!first) {
      first = &w;
    } else if (w.start >= first->end || w.end <= first->start) {
      return {first, w.expected_person_seconds - first->expected_person_seconds};
    }
  }
  return {first, std::numeric_limits<double>::max()};
}

}  // namespace

// Zones are placed one at a time, the one that would lose most by waiting (largest regret)
// first, each in its quietest window that does not overlap one already placed.
DaySchedule PlanDay(const SiteModel& model, const CleaningRules& rules,
                    const ScheduleRequest& request) {
  if (!(request.duration_s >= 60 && request.duration_s <= 86400)) {
    throw InvalidInput("duration must be between 1 minute and 24 hours");
  }
  if (!(request.step_s >= 60)) throw InvalidInput("step must be at least 1 minute");
  const std::vector<const ZoneModel*> zones = ZonesToPlan(model, request);
  DaySchedule plan;
  plan.date = request.date;
  plan.day_start = maps::LocalToUtc(model.site.timezone, request.date, 0);
  plan.day_end = maps::LocalToUtc(model.site.timezone, request.date, 86400);
  plan.allowed = AllowedIntervals(model.site.timezone, rules, request.date);
  std::vector<std::vector<CleaningWindow>> candidates;
  for (const ZoneModel* z : zones) {
    candidates.push_back(CandidateWindows(model, *z, plan.allowed, request));
  }
  std::vector<Interval> taken;
  std::vector<bool> placed(zones.size(), false);
  for (size_t round = 0; round < zones.size(); ++round) {
    double best_regret = -1;
    size_t pick = zones.size();
    const CleaningWindow* pick_window = nullptr;
    for (size_t z = 0; z < zones.size(); ++z) {
      if (placed[z]) continue;
      const auto [window, regret] = BestWithRegret(candidates[z], taken);
      if (window != nullptr && regret > best_regret) {
        best_regret = regret;
        pick = z;
        pick_window = window;
      }
    }
    if (pick == zones.size()) break;
    placed[pick] = true;
    taken.push_back({pick_window->start, pick_window->end});
    plan.windows.push_back({zones[pick]->zone.name, *pick_window});
  }
  for (size_t z = 0; z < zones.size(); ++z) {
    if (!placed[z]) plan.unscheduled.push_back(zones[z]->zone.name);
  }
  std::sort(plan.windows.begin(), plan.windows.end(),
            [](const ScheduledZone& a, const ScheduledZone& b) {
              return a.window.start < b.window.start;
            });
  return plan;
}

}  // namespace cleanmap::planning

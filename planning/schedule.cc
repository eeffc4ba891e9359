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

DaySchedule PlanDay(const SiteModel& model, const CleaningRules& rules,
                    const ScheduleRequest& request) {
  if (!(request.duration_s >= 60 && request.duration_s <= 86400)) {
    throw InvalidInput("duration must be between 1 minute and 24 hours");
  }
  if (!(request.step_s >= 60)) throw InvalidInput("step must be at least 1 minute");
  std::vector<const ZoneModel*> zones;
  if (request.zones.empty()) {
    for (const ZoneModel& z : model.zones) zones.push_back(&z);
  }
  for (const std::string& name : request.zones) {
    const ZoneModel* z = model.FindZone(name);
    if (z == nullptr) throw NotFound("no zone '" + name + "' at site '" + model.site.id + "'");
    if (std::find(zones.begin(), zones.end(), z) == zones.end()) zones.push_back(z);
  }
  const std::string& tz = model.site.timezone;
  DaySchedule plan;
  plan.date = request.date;
  plan.day_start = maps::LocalToUtc(tz, request.date, 0);
  plan.day_end = maps::LocalToUtc(tz, request.date, 86400);
  std::vector<Interval> allowed, cuts;
  for (const auto& [a, b] : rules.hours[static_cast<size_t>(request.date.weekday)]) {
    allowed.push_back(
        {maps::LocalToUtc(tz, request.date, a), maps::LocalToUtc(tz, request.date, b)});
  }
  for (const auto& [a, b] : rules.excluded_daily) {
    cuts.push_back({maps::LocalToUtc(tz, request.date, a), maps::LocalToUtc(tz, request.date, b)});
  }
  cuts.insert(cuts.end(), rules.excluded.begin(), rules.excluded.end());
  std::sort(allowed.begin(), allowed.end());
  plan.allowed = Subtract(allowed, cuts);

  // Candidate windows per zone, each fully inside one allowed interval.
  struct Candidate {
    CleaningWindow window;
  };
  std::vector<std::vector<Candidate>> candidates(zones.size());
  for (size_t z = 0; z < zones.size(); ++z) {
    for (const Interval& i : plan.allowed) {
      for (double start = i.first; start + request.duration_s <= i.second + 1e-6;
           start += request.step_s) {
        candidates[z].push_back(
            {EvaluateWindow(model, *zones[z], start, start + request.duration_s)});
      }
    }
    std::stable_sort(candidates[z].begin(), candidates[z].end(),
                     [](const Candidate& a, const Candidate& b) {
                       return a.window.expected_person_seconds < b.window.expected_person_seconds;
                     });
  }
  std::vector<Interval> taken;
  auto free = [&](const CleaningWindow& w) {
    for (const Interval& t : taken) {
      if (w.start < t.second - 1e-6 && t.first < w.end - 1e-6) return false;
    }
    return true;
  };
  std::vector<bool> placed(zones.size(), false);
  for (size_t round = 0; round < zones.size(); ++round) {
    // Regret: how much worse the zone's second-best free window is than its best.
    double best_regret = -1;
    size_t pick = zones.size();
    const CleaningWindow* pick_window = nullptr;
    for (size_t z = 0; z < zones.size(); ++z) {
      if (placed[z]) continue;
      const CleaningWindow* first = nullptr;
      const CleaningWindow* second = nullptr;
      for (const Candidate& c : candidates[z]) {
        if (!free(c.window)) continue;
        if (!first) {
          first = &c.window;
        } else if (c.window.start >= first->end || c.window.end <= first->start) {
          second = &c.window;  // an alternative that does not overlap the best
          break;
        }
      }
      if (!first) continue;
      const double regret = second
                                ? second->expected_person_seconds - first->expected_person_seconds
                                : std::numeric_limits<double>::max();
      if (regret > best_regret) {
        best_regret = regret;
        pick = z;
        pick_window = first;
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

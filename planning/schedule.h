// A day's cleaning plan for one robot: a window per zone, inside the site's cleaning hours and
// outside its excluded periods, where the zone's presence model expects the fewest people, no
// two windows overlapping. Zones are placed greedily by regret: the zone that would lose most by
// not getting its best remaining window is placed first.
#pragma once

#include <string>
#include <vector>

#include "maps/local_time.h"
#include "planning/planner.h"

namespace cleanmap::planning {

struct ScheduleRequest {
  maps::LocalDate date;            // the site's local day
  std::vector<std::string> zones;  // in any order; empty: every zone of the site
  double duration_s = 1800;        // per zone
  double step_s = 900;             // spacing of candidate starts
};

struct ScheduledZone {
  std::string zone;
  CleaningWindow window;
};

struct DaySchedule {
  maps::LocalDate date;                            // the site's local day
  double day_start = 0, day_end = 0;               // its midnights, UTC
  std::vector<std::pair<double, double>> allowed;  // cleaning time of the day, UTC
  std::vector<ScheduledZone> windows;              // by start time
  std::vector<std::string> unscheduled;            // no free window was left for these
};

// Throws NotFound for an unknown zone, InvalidInput for a bad duration or step.
DaySchedule PlanDay(const SiteModel& model, const CleaningRules& rules,
                    const ScheduleRequest& request);

}  // namespace cleanmap::planning

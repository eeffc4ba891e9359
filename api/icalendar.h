// Day schedules as an RFC 5545 iCalendar (text/calendar) for fleet schedulers and calendar
// applications: one VEVENT per zone window, and one VTODO per zone no window could be found for
// (so a calendar is never empty, which RFC 5545 does not allow, and nobody mistakes "no window"
// for "nothing to clean"). Times in UTC, CRLF line ends, lines folded at 75 octets, text escaped.
#pragma once

#include <string>
#include <vector>

#include "planning/schedule.h"

namespace cleanmap::api {

struct CalendarInfo {
  std::string site_id;
  std::string site_name;  // X-WR-CALNAME "Cleaning: NAME"
  std::string timezone;   // X-WR-TIMEZONE, for applications that show local times
  double stamp = 0;       // DTSTAMP: when the calendar was made
  // A re-plan carries the site's data version as SEQUENCE and the time of the data it was
  // planned from as LAST-MODIFIED, so a calendar replaces the events of the same UID with it.
  int64_t sequence = 0;
  double last_modified = 0;
};

// UIDs are stable for a site, day and zone.
std::string ScheduleToICalendar(const CalendarInfo& info,
                                const std::vector<planning::DaySchedule>& days);

}  // namespace cleanmap::api

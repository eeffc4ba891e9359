// A day schedule as an RFC 5545 iCalendar (text/calendar) for fleet schedulers: one VEVENT per
// zone window, times in UTC, CRLF line ends, long lines folded at 75 octets, text escaped.
#pragma once

#include <string>

#include "planning/schedule.h"

namespace cleanmap::api {

// `stamp` is the DTSTAMP (when the calendar was made); UIDs are stable for a site, day and zone
// so that a re-planned day replaces its events in the receiving calendar.
std::string ScheduleToICalendar(const std::string& site_id, const planning::DaySchedule& plan,
                                double stamp);

}  // namespace cleanmap::api

#include "api/icalendar.h"

#include <cmath>
#include <cstdio>

#include "common/time_format.h"

namespace cleanmap::api {
namespace {

// 20261207T093000Z
std::string IcalTime(double t) {
  std::string out;
  for (char c : FormatRfc3339(std::floor(t))) {
    if (c != '-' && c != ':') out += c;
  }
  return out;
}

// TEXT values: backslash, semicolon, comma and newlines escaped (RFC 5545 3.3.11).
std::string EscapeText(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\\' || c == ';' || c == ',') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c != '\r') {
      out += c;
    }
  }
  return out;
}

// Content lines of at most 75 octets, continued with CRLF + space (never inside a UTF-8
// sequence).
void AddLine(std::string* out, const std::string& line) {
  size_t start = 0, limit = 75;
  while (line.size() - start > limit) {
    size_t cut = start + limit;
    while (cut > start && (static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80) --cut;
    *out += line.substr(start, cut - start) + "\r\n ";
    start = cut;
    limit = 74;  // the leading space counts
  }
  *out += line.substr(start) + "\r\n";
}

}  // namespace

namespace {

std::string DayText(const maps::LocalDate& date, const char* separator) {
  char day[16];
  std::snprintf(day, sizeof day, "%04d%s%02u%s%02u", date.year, separator, date.month, separator,
                date.day);
  return day;
}

// The properties every component of one plan shares.
void AddCommon(std::string* out, const CalendarInfo& info, const std::string& uid) {
  AddLine(out, "UID:" + EscapeText(uid) + "@cleanmap");
  AddLine(out, "DTSTAMP:" + IcalTime(info.stamp));
  AddLine(out, "LAST-MODIFIED:" + IcalTime(info.last_modified));
  AddLine(out, "SEQUENCE:" + std::to_string(info.sequence));
}

void AddWindow(std::string* out, const CalendarInfo& info, const std::string& day,
               const planning::ScheduledZone& w) {
  char people[64];
  std::snprintf(people, sizeof people, "%.2f people expected (model: %s, confidence %.2f)",
                w.window.expected_people, ToString(w.window.model), w.window.confidence);
  AddLine(out, "BEGIN:VEVENT");
  AddCommon(out, info, info.site_id + "-" + day + "-" + w.zone);
  AddLine(out, "DTSTART:" + IcalTime(w.window.start));
  AddLine(out, "DTEND:" + IcalTime(w.window.end));
  AddLine(out, "SUMMARY:" + EscapeText("Clean " + w.zone + " (" + info.site_name + ")"));
  AddLine(out, "DESCRIPTION:" + EscapeText(people));
  AddLine(out, "CATEGORIES:CLEANING");
  AddLine(out, "TRANSP:OPAQUE");
  AddLine(out, "END:VEVENT");
}

// A zone without a window that day: a to-do due at the day's end, for a person to place.
void AddUnplaced(std::string* out, const CalendarInfo& info, const planning::DaySchedule& plan,
                 const std::string& zone) {
  const std::string day = DayText(plan.date, "");
  AddLine(out, "BEGIN:VTODO");
  AddCommon(out, info, info.site_id + "-" + day + "-" + zone + "-unplaced");
  AddLine(out, "DUE:" + IcalTime(plan.day_end));
  AddLine(out, "SUMMARY:" + EscapeText("Place the cleaning of " + zone + " (" + info.site_name +
                                       ") by hand"));
  AddLine(out,
          "DESCRIPTION:" + EscapeText("No free window inside the cleaning hours of " +
                                      DayText(plan.date, "-") + " was left for " + zone + "."));
  AddLine(out, "CATEGORIES:CLEANING");
  AddLine(out, "STATUS:NEEDS-ACTION");
  AddLine(out, "X-CLEANMAP-UNSCHEDULED-ZONE:" + EscapeText(zone));
  AddLine(out, "END:VTODO");
}

// A site without zones has nothing to plan: said once, so the calendar is not empty.
void AddNoZones(std::string* out, const CalendarInfo& info, const planning::DaySchedule& plan) {
  AddLine(out, "BEGIN:VTODO");
  AddCommon(out, info, info.site_id + "-" + DayText(plan.date, "") + "-no-zones");
  AddLine(out, "SUMMARY:" + EscapeText("Draw the cleaning zones of " + info.site_name +
                                       ": there is nothing to schedule yet"));
  AddLine(out, "STATUS:NEEDS-ACTION");
  AddLine(out, "END:VTODO");
}

}  // namespace

std::string ScheduleToICalendar(const CalendarInfo& info,
                                const std::vector<planning::DaySchedule>& days) {
  std::string out;
  AddLine(&out, "BEGIN:VCALENDAR");
  AddLine(&out, "VERSION:2.0");
  AddLine(&out, "PRODID:-//cleanmap//cleaning schedule//EN");
  AddLine(&out, "CALSCALE:GREGORIAN");
  AddLine(&out, "METHOD:PUBLISH");
  AddLine(&out, "X-WR-CALNAME:" + EscapeText("Cleaning: " + info.site_name));
  if (!info.timezone.empty()) AddLine(&out, "X-WR-TIMEZONE:" + EscapeText(info.timezone));
  bool any = false;
  for (const planning::DaySchedule& plan : days) {
    const std::string day = DayText(plan.date, "");
    for (const auto& w : plan.windows) AddWindow(&out, info, day, w);
    for (const auto& zone : plan.unscheduled) AddUnplaced(&out, info, plan, zone);
    any = any || !plan.windows.empty() || !plan.unscheduled.empty();
  }
  if (!any && !days.empty()) AddNoZones(&out, info, days.front());
  AddLine(&out, "END:VCALENDAR");
  return out;
}

}  // namespace cleanmap::api

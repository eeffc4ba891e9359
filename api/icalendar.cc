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

std::string ScheduleToICalendar(const std::string& site_id, const planning::DaySchedule& plan,
                                double stamp) {
  std::string out;
  AddLine(&out, "BEGIN:VCALENDAR");
  AddLine(&out, "VERSION:2.0");
  AddLine(&out, "PRODID:-//cleanmap//cleaning schedule//EN");
  AddLine(&out, "CALSCALE:GREGORIAN");
  AddLine(&out, "METHOD:PUBLISH");
  char day[16];
  std::snprintf(day, sizeof day, "%04d%02u%02u", plan.date.year, plan.date.month, plan.date.day);
  for (const auto& w : plan.windows) {
    char people[64];
    std::snprintf(people, sizeof people, "%.2f", w.window.expected_people);
    AddLine(&out, "BEGIN:VEVENT");
    AddLine(&out,
            "UID:" + EscapeText(site_id + "-" + std::string(day) + "-" + w.zone) + "@cleanmap");
    AddLine(&out, "DTSTAMP:" + IcalTime(stamp));
    AddLine(&out, "DTSTART:" + IcalTime(w.window.start));
    AddLine(&out, "DTEND:" + IcalTime(w.window.end));
    AddLine(&out, "SUMMARY:" + EscapeText("Clean " + w.zone + " (" + site_id + ")"));
    AddLine(&out,
            "DESCRIPTION:" + EscapeText(std::string(people) + " people expected (model: " +
                                        ToString(w.window.model) + ", confidence " +
                                        std::to_string(w.window.confidence).substr(0, 4) + ")"));
    AddLine(&out, "CATEGORIES:CLEANING");
    AddLine(&out, "TRANSP:OPAQUE");
    AddLine(&out, "END:VEVENT");
  }
  AddLine(&out, "END:VCALENDAR");
  return out;
}

}  // namespace cleanmap::api

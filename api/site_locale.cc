#include "api/site_locale.h"

#include <date/tz.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "common/errors.h"
#include "common/time_format.h"

namespace cleanmap::api {
namespace {

// The zone's offset at t in whole minutes. RFC 3339 offsets have no seconds; the few zones with
// odd seconds (local mean time before 1972) get their wall clock shifted by those seconds
// instead, so that the text always names the instant t.
int OffsetMinutes(const std::string& timezone, double t) {
  const date::time_zone* zone = nullptr;
  try {
    zone = date::locate_zone(timezone);
  } catch (const std::exception&) {
    throw InvalidInput("unknown IANA time zone '" + timezone + "'");
  }
  const date::sys_seconds utc{std::chrono::seconds{static_cast<int64_t>(std::floor(t))}};
  return static_cast<int>(zone->get_info(utc).offset.count() / 60);
}

std::string OffsetText(int minutes) {
  char buf[16];
  const int a = std::abs(minutes);
  std::snprintf(buf, sizeof buf, "%c%02d:%02d", minutes < 0 ? '-' : '+', a / 60, a % 60);
  return buf;
}

// `YYYY-MM-DDTHH:MM:SS[.mmm]` of the wall clock and the offset.
std::pair<std::string, std::string> WallClock(const std::string& timezone, double t) {
  const int offset = OffsetMinutes(timezone, t);
  std::string text = FormatRfc3339(t + offset * 60.0);
  text.pop_back();  // the `Z`: this is local time now
  return {text, OffsetText(offset)};
}

// Country code by zone name, from zone.tab (`CC<TAB>coordinates<TAB>Zone[<TAB>comments]`).
std::map<std::string, std::string> ReadZoneTab(const std::string& tzdata_dir) {
  std::map<std::string, std::string> countries;
  std::ifstream in(std::filesystem::path(tzdata_dir) / "zone.tab");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string country, coordinates, zone;
    if (std::getline(fields, country, '\t') && std::getline(fields, coordinates, '\t') &&
        std::getline(fields, zone, '\t')) {
      countries.emplace(zone, country);
    }
  }
  return countries;
}

// Read once per folder: reports are rendered by several workers at once.
const std::map<std::string, std::string>& ZoneTab(const std::string& tzdata_dir) {
  static std::mutex mutex;
  static std::map<std::string, std::map<std::string, std::string>> tables;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = tables.find(tzdata_dir);
  if (it == tables.end()) it = tables.emplace(tzdata_dir, ReadZoneTab(tzdata_dir)).first;
  return it->second;
}

// The zone a link names, from the tz folder's symbolic links (US/Eastern -> America/New_York);
// "" if it is none.
std::string LinkTarget(const std::string& timezone, const std::string& tzdata_dir) {
  std::error_code error;
  const auto root = std::filesystem::canonical(tzdata_dir, error);
  if (error) return "";
  const auto target = std::filesystem::canonical(root / timezone, error);
  if (error) return "";
  const auto relative = target.lexically_relative(root);
  if (relative.empty() || *relative.begin() == "..") return "";
  return relative.generic_string();
}

}  // namespace

std::string FormatLocalRfc3339(const std::string& timezone, double t) {
  const auto [clock, offset] = WallClock(timezone, t);
  return clock + offset;
}

std::string FormatLocalMinutes(const std::string& timezone, double t) {
  const auto [clock, offset] = WallClock(timezone, std::floor(t));
  return clock.substr(0, 10) + " " + clock.substr(11, 5) + " " + offset;
}

std::string FormatLocalClock(const std::string& timezone, double t) {
  const auto [clock, offset] = WallClock(timezone, std::floor(t));
  return clock.substr(11, 5) + " " + offset;
}

std::string FormatLocalDay(const std::string& timezone, double t) {
  return WallClock(timezone, std::floor(t)).first.substr(0, 10);
}

std::string ZoneCountry(const std::string& timezone, const std::string& tzdata_dir) {
  const auto& table = ZoneTab(tzdata_dir);
  // The name first: since 2022 many Caribbean zones are links to America/Puerto_Rico, yet
  // zone.tab still lists each under its own country (America/Anguilla is AI, not PR).
  if (const auto it = table.find(timezone); it != table.end()) return it->second;
  if (const auto it = table.find(LinkTarget(timezone, tzdata_dir)); it != table.end()) {
    return it->second;
  }
  return "";
}

PaperSize PaperSizeFor(const std::string& timezone, const std::string& tzdata_dir) {
  // The United States with its territories, Canada, Mexico, the Philippines, and the Latin
  // American countries whose offices print on Letter.
  static const std::set<std::string> kLetter = {"US", "PR", "GU", "VI", "AS", "MP", "UM",
                                                "CA", "MX", "PH", "CL", "CO", "CR", "VE",
                                                "GT", "DO", "PA", "SV", "NI"};
  return kLetter.count(ZoneCountry(timezone, tzdata_dir)) ? PaperSize::kLetter : PaperSize::kA4;
}

const char* CssPageSize(PaperSize size) { return size == PaperSize::kLetter ? "letter" : "A4"; }

}  // namespace cleanmap::api

// How the people at a site read times and print pages, decided from the site's IANA time zone:
// wall-clock times with the UTC offset in force at that instant (a facilities manager in Rome
// reads `10:05 +01:00`, not `09:05Z`), and the paper size of the zone's country. For reports;
// instants stay UTC everywhere else on the wire.
#pragma once

#include <string>

namespace cleanmap::api {

// Where Debian's date/tz (built with USE_OS_TZDB) reads zones, and where tzdata puts zone.tab.
inline constexpr const char* kTzDataDir = "/usr/share/zoneinfo";

// RFC 3339 in the zone's local time with its offset, `2026-12-07T10:05:00+01:00` (milliseconds
// only when t has a fraction, as FormatRfc3339): the same instant as FormatRfc3339(t).
// InvalidInput for an unknown zone.
std::string FormatLocalRfc3339(const std::string& timezone, double t);

// For pages people read: `2026-12-07 10:05 +01:00` (seconds dropped, not rounded, so a mission
// that started at 10:05:59 does not read as having started at 10:06).
std::string FormatLocalMinutes(const std::string& timezone, double t);

// The local time of day only, `10:05 +01:00`, for a second time on the same page and day.
std::string FormatLocalClock(const std::string& timezone, double t);

// The local calendar day of t, `2026-12-07`.
std::string FormatLocalDay(const std::string& timezone, double t);

enum class PaperSize { kA4, kLetter };

// The ISO 3166 code of the country the tz database's zone.tab puts the zone in, following a link
// the table does not list (US/Eastern is America/New_York); "" for a zone of no country (UTC,
// Etc/GMT+5) or when zone.tab cannot be read.
std::string ZoneCountry(const std::string& timezone, const std::string& tzdata_dir = kTzDataDir);

// Letter for the countries that print on it (the United States and its territories, Canada,
// Mexico, the Philippines and a few in Latin America), A4 for every other country and for zones
// of no country (A4 is the international standard).
PaperSize PaperSizeFor(const std::string& timezone, const std::string& tzdata_dir = kTzDataDir);

// The CSS `@page { size: ... }` value: `A4` or `letter`.
const char* CssPageSize(PaperSize size);

}  // namespace cleanmap::api

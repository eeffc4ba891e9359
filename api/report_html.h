// A mission report as one self-contained HTML page (maps as inline SVG with embedded PNGs, no
// scripts, print styles on the paper of the site's country), for operators and the nightly
// report folder, and that folder's index page. Times are the site's local time with its UTC
// offset (`2026-12-07 10:05 +01:00`); a table with nothing in it says "none".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "maps/mission_data.h"
#include "mapstore/map_store.h"
#include "planning/mission_report.h"

namespace cleanmap::api {

// Renders the coverage map (floor swept and not, walls and shelves, dirt found with each listed
// spot's number, zone outlines) and the mission's person-seconds map with a numeric legend from
// the store, and the page around them.
std::string MissionReportHtml(mapstore::MapStore& store, const planning::MissionReport& report);

// One line of the nightly index.
struct ReportIndexEntry {
  std::string mission, robot;
  std::optional<double> start_t, end_t;
  double duration_s = 0, covered_m2 = 0;
  int dirt_spots = 0;  // all of them, listed in the report or not
  int people_met = 0;
};
ReportIndexEntry IndexEntryOf(const planning::MissionReport& report);

// The index of one local day's reports (MISSION.html beside it), in the entries' order.
std::string ReportIndexHtml(const maps::Site& site, const std::string& local_date,
                            const std::vector<ReportIndexEntry>& entries);

}  // namespace cleanmap::api

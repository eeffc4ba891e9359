// A mission report as one self-contained HTML page (images embedded as data: URIs, no scripts,
// print styles), for operators and the nightly report folder.
#pragma once

#include <string>

#include "mapstore/map_store.h"
#include "planning/mission_report.h"

namespace cleanmap::api {

// Renders the coverage map (swept cells over the site's static map, dirt spots) and the
// mission's person-seconds heatmap from the store, and the page around them.
std::string MissionReportHtml(mapstore::MapStore& store, const planning::MissionReport& report);

}  // namespace cleanmap::api

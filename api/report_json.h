// A mission report (mapstore/mission_report.h) as JSON: the body of report.json and of the
// nightly `cleanmap report` files.
#pragma once

#include <nlohmann/json.hpp>

#include "mapstore/mission_report.h"

namespace cleanmap::api {

nlohmann::json MissionReportToJson(const mapstore::MissionReport& report);

}  // namespace cleanmap::api

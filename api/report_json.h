// A mission report (mapstore/mission_report.h) as JSON: the body of report.json and of the
// nightly `cleanmap report` files.
#pragma once

#include <nlohmann/json.hpp>

#include "planning/mission_report.h"

namespace cleanmap::api {

nlohmann::json MissionReportToJson(const planning::MissionReport& report);

}  // namespace cleanmap::api

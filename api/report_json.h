// A mission report (planning/mission_report.h) as JSON: the body of report.json and of the
// nightly `cleanmap report` files. Instants are UTC (`start`, `end`, `first_seen`), each beside
// the same instant in the site's local time with its offset (`start_local`: RFC 3339 too,
// `2026-12-07T10:05:00+01:00`), for readers who print them as they are.
#pragma once

#include <nlohmann/json.hpp>

#include "planning/mission_report.h"

namespace cleanmap::api {

nlohmann::json MissionReportToJson(const planning::MissionReport& report);

}  // namespace cleanmap::api

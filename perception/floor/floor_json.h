// A floor frame's result as JSON, the same for `cleanmap detect-floor` and the HTTP routes.
#pragma once

#include <nlohmann/json.hpp>

#include "perception/floor/floor_pipeline.h"

namespace cleanmap::perception {

// Floor model (camera frame), objects (camera frame and, with `in_map`, map frame), dirt blocks
// (only the dirty ones listed) and the number of map cells observed.
nlohmann::json FloorResultToJson(const FloorFrameResult& result, const DirtDetectorConfig& dirt,
                                 bool in_map);

}  // namespace cleanmap::perception

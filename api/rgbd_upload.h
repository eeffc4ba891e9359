// A forward RGB-D camera frame as uploaded: multipart/form-data with `depth` (PNG, 16-bit
// millimetres), optional `color` (PNG, 8-bit, registered to depth: used for the legs' colour
// histograms in memory, never stored or answered) and optional `metadata` (a JSON object;
// `intrinsics` overrides the configured camera). Kept apart from the routes so the fuzzer
// drives exactly what the routes parse.
#pragma once

#include <nlohmann/json.hpp>

#include "api/api_types.h"
#include "perception/rgbd/rgbd_people.h"

namespace cleanmap::api {

struct RgbdUpload {
  perception::RgbdFrame frame;
  nlohmann::json metadata = nlohmann::json::object();
};

// Throws ApiError 415 for another content type and InvalidInput for a missing or bad part.
RgbdUpload ParseRgbdUpload(const ApiRequest& request, const perception::CameraIntrinsics& base);

}  // namespace cleanmap::api

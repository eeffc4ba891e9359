// A floor RGB-D frame as uploaded: multipart/form-data with `color` (PNG, 8-bit), `depth` (PNG,
// 16-bit millimetres, registered to colour), optional `ignore` (PNG mask, depth's size) and
// optional `metadata` (a JSON object; `intrinsics` overrides the configured camera). Kept apart
// from the routes so the fuzzer drives exactly what the routes parse.
#pragma once

#include <nlohmann/json.hpp>

#include "api/api_types.h"
#include "perception/floor/floor_pipeline.h"

namespace cleanmap::api {

struct FloorUpload {
  perception::FloorFrame frame;
  perception::FloorPipelineConfig config;  // the server's, with the upload's intrinsics
  nlohmann::json metadata = nlohmann::json::object();
};

// Shared by the camera uploads (floor and forward): the `metadata` part as a JSON object (empty
// when absent), and the camera its `intrinsics` name (finite, fx and fy > 0), or `base`.
// InvalidInput for anything else.
nlohmann::json MetadataPart(const ApiRequest& request);
perception::CameraIntrinsics IntrinsicsOf(const nlohmann::json& metadata,
                                          const perception::CameraIntrinsics& base);

// Throws ApiError 415 for another content type and InvalidInput for a missing or bad part.
FloorUpload ParseFloorUpload(const ApiRequest& request,
                             const perception::FloorPipelineConfig& base);

}  // namespace cleanmap::api

#include "api/rgbd_upload.h"

#include <cmath>

#include "api/json_body.h"
#include "api/multipart.h"
#include "common/errors.h"
#include "perception/floor/image_io.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

perception::CameraIntrinsics IntrinsicsOf(const json& k) {
  const perception::CameraIntrinsics out{
      RequireNumber(k, "fx", "/intrinsics"), RequireNumber(k, "fy", "/intrinsics"),
      RequireNumber(k, "cx", "/intrinsics"), RequireNumber(k, "cy", "/intrinsics")};
  if (!(out.fx > 0 && out.fy > 0 && std::isfinite(out.fx) && std::isfinite(out.fy) &&
        std::isfinite(out.cx) && std::isfinite(out.cy))) {
    throw InvalidInput("/metadata/intrinsics needs finite fx, fy > 0 and cx, cy");
  }
  return out;
}

}  // namespace

RgbdUpload ParseRgbdUpload(const ApiRequest& r, const perception::CameraIntrinsics& base) {
  if (!IsMultipartFormData(r.Header("content-type").value_or(""))) {
    throw ApiError(415, "Unsupported media type",
                   "send the frame as multipart/form-data with fields depth, color and metadata");
  }
  RgbdUpload out;
  out.frame.intrinsics = base;
  if (const auto it = r.parts.find("metadata"); it != r.parts.end()) {
    try {
      out.metadata = json::parse(it->second.content);
    } catch (const json::exception& e) {
      throw InvalidInput(std::string("metadata is not valid JSON: ") + e.what());
    }
    if (!out.metadata.is_object()) throw InvalidInput("metadata must be a JSON object");
    if (out.metadata.contains("intrinsics")) {
      out.frame.intrinsics = IntrinsicsOf(out.metadata["intrinsics"]);
    }
  }
  const auto depth = r.parts.find("depth");
  if (depth == r.parts.end()) {
    throw InvalidInput(
        "multipart field 'depth' is missing: send depth (16-bit PNG, mm), optionally color and "
        "metadata, as multipart/form-data");
  }
  out.frame.depth = perception::DecodeDepth(depth->second.content, "depth");
  if (const auto it = r.parts.find("color"); it != r.parts.end()) {
    out.frame.color = perception::DecodeColor(it->second.content, "color");
    if (out.frame.color.width != out.frame.depth.width ||
        out.frame.color.height != out.frame.depth.height) {
      throw InvalidInput("the colour image must have the depth image's size, registered to it");
    }
  }
  return out;
}

}  // namespace cleanmap::api

#include "api/floor_upload.h"

#include <cmath>

#include "api/json_body.h"
#include "api/multipart.h"
#include "common/errors.h"
#include "perception/floor/image_io.h"

namespace cleanmap::api {
namespace {

using nlohmann::json;

const FormPart& RequirePart(const ApiRequest& r, const std::string& name) {
  const auto it = r.parts.find(name);
  if (it == r.parts.end()) {
    throw InvalidInput("multipart field '" + name +
                       "' is missing: send color, depth (and metadata) as multipart/form-data");
  }
  return it->second;
}

}  // namespace

json MetadataPart(const ApiRequest& r) {
  const auto it = r.parts.find("metadata");
  if (it == r.parts.end()) return json::object();
  json metadata;
  try {
    metadata = json::parse(it->second.content);
  } catch (const json::exception& e) {
    throw InvalidInput(std::string("metadata is not valid JSON: ") + e.what());
  }
  if (!metadata.is_object()) throw InvalidInput("metadata must be a JSON object");
  return metadata;
}

perception::CameraIntrinsics IntrinsicsOf(const json& metadata,
                                          const perception::CameraIntrinsics& base) {
  if (!metadata.contains("intrinsics")) return base;
  const json& k = metadata["intrinsics"];
  const perception::CameraIntrinsics out{
      RequireNumber(k, "fx", "/intrinsics"), RequireNumber(k, "fy", "/intrinsics"),
      RequireNumber(k, "cx", "/intrinsics"), RequireNumber(k, "cy", "/intrinsics")};
  if (!(out.fx > 0 && out.fy > 0 && std::isfinite(out.fx) && std::isfinite(out.fy) &&
        std::isfinite(out.cx) && std::isfinite(out.cy))) {
    throw InvalidInput("/metadata/intrinsics needs finite fx, fy > 0 and cx, cy");
  }
  return out;
}

FloorUpload ParseFloorUpload(const ApiRequest& r, const perception::FloorPipelineConfig& base) {
  if (!IsMultipartFormData(r.Header("content-type").value_or(""))) {
    throw ApiError(415, "Unsupported media type",
                   "send the frame as multipart/form-data with fields color, depth and metadata");
  }
  FloorUpload out;
  out.config = base;
  out.metadata = MetadataPart(r);
  out.config.intrinsics = IntrinsicsOf(out.metadata, base.intrinsics);
  out.frame.color = perception::DecodeColor(RequirePart(r, "color").content, "color");
  out.frame.depth = perception::DecodeDepth(RequirePart(r, "depth").content, "depth");
  if (const auto it = r.parts.find("ignore"); it != r.parts.end()) {
    out.frame.ignore = perception::DecodeMask(it->second.content, "ignore");
    if (out.frame.ignore.width != out.frame.depth.width ||
        out.frame.ignore.height != out.frame.depth.height) {
      throw InvalidInput("the ignore mask must have the depth image's size");
    }
  }
  return out;
}

}  // namespace cleanmap::api

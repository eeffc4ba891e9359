#include "api/rgbd_upload.h"

#include "api/floor_upload.h"
#include "api/multipart.h"
#include "common/errors.h"
#include "perception/floor/image_io.h"

namespace cleanmap::api {

RgbdUpload ParseRgbdUpload(const ApiRequest& r, const perception::CameraIntrinsics& base) {
  if (!IsMultipartFormData(r.Header("content-type").value_or(""))) {
    throw ApiError(415, "Unsupported media type",
                   "send the frame as multipart/form-data with fields depth, color and metadata");
  }
  RgbdUpload out;
  out.metadata = MetadataPart(r);
  out.frame.intrinsics = IntrinsicsOf(out.metadata, base);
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

// Camera-frame uploads as the router receives them: a multipart/form-data body split into parts
// (api/multipart.h), then the floor routes' and the forward camera's frame parsers
// (api/floor_upload.h, api/rgbd_upload.h: parts, metadata JSON, PNG decoding through OpenCV).
//
// The first byte picks the shape of the input: with its top bit set, the rest starts with a
// Content-Type line whose boundary parameter is used (the boundary parser is fuzzed too);
// otherwise the whole rest is a body with a fixed boundary.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "api/floor_upload.h"
#include "api/multipart.h"
#include "api/rgbd_upload.h"
#include "common/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cleanmap;
  if (size < 1) return 0;
  std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
  std::string content_type = "multipart/form-data; boundary=cleanmap-fuzz-boundary";
  if (data[0] & 0x80) {
    const size_t line_end = rest.find('\n');
    if (line_end == std::string_view::npos) return 0;
    content_type = std::string(rest.substr(0, line_end));
    rest.remove_prefix(line_end + 1);
  }
  const auto boundary = api::MultipartBoundary(content_type);
  if (!boundary) return 0;
  api::ApiRequest request;
  request.headers["content-type"] = content_type;
  try {
    request.parts = api::ParseMultipartFormData(rest, *boundary);
  } catch (const InvalidInput&) {
    return 0;
  }
  for (const auto& [name, part] : request.parts) {
    // A part's content lies inside the body and never holds the delimiter that ends it.
    if (part.content.size() > rest.size() ||
        part.content.find("\r\n--" + *boundary) != std::string::npos) {
      std::fprintf(stderr, "part '%s' overruns its delimiter\n", name.c_str());
      std::abort();
    }
  }
  try {
    const auto upload = api::ParseFloorUpload(request, {});
    // A frame that parses has both images, and a mask (if any) of the depth image's size.
    const auto& f = upload.frame;
    if (f.color.empty() || f.depth.empty() ||
        (!f.ignore.empty() &&
         (f.ignore.width != f.depth.width || f.ignore.height != f.depth.height))) {
      std::fprintf(stderr, "accepted a frame that is not whole\n");
      std::abort();
    }
  } catch (const InvalidInput&) {
  } catch (const api::ApiError&) {
  } catch (const std::exception& e) {
    // Anything else would reach the client as a 500 without a clear message.
    std::fprintf(stderr, "unexpected exception: %s\n", e.what());
    std::abort();
  }
  try {
    const auto upload = api::ParseRgbdUpload(request, {});
    // A forward frame that parses has depth, and colour (if any) of its size.
    const auto& f = upload.frame;
    if (f.depth.empty() || (!f.color.empty() &&
                            (f.color.width != f.depth.width || f.color.height != f.depth.height))) {
      std::fprintf(stderr, "accepted a forward frame that is not whole\n");
      std::abort();
    }
  } catch (const InvalidInput&) {
  } catch (const api::ApiError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "unexpected exception (rgbd): %s\n", e.what());
    std::abort();
  }
  return 0;
}

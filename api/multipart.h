// multipart/form-data bodies (RFC 7578 on RFC 2046's multipart syntax), parsed by cleanmap from
// the whole body. cpp-httplib 0.11.4 parses multipart while it reads and rejects valid bodies
// whose bytes arrive in small TCP segments (found by fuzz/fuzz_frame_uploads), so the server
// hands multipart bodies through raw and the router parses them here.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "api/api_types.h"

namespace cleanmap::api {

struct MultipartLimits {
  size_t max_parts = 32;
  size_t max_header_bytes = 8192;  // of one part's header block
};

// Whether a Content-Type value is multipart/form-data (media types are case-insensitive).
bool IsMultipartFormData(std::string_view content_type);

// The boundary parameter of a `multipart/form-data` Content-Type value (token or quoted
// string, 1..70 characters); nullopt for another type or a missing or bad boundary.
std::optional<std::string> MultipartBoundary(std::string_view content_type);

// The named parts of a body. Throws InvalidInput saying what is wrong for a body that does not
// start with the boundary, is cut short before the closing boundary, has a part without
// `Content-Disposition: form-data; name=...`, repeats a name, or exceeds the limits.
std::map<std::string, FormPart> ParseMultipartFormData(std::string_view body,
                                                       std::string_view boundary,
                                                       const MultipartLimits& limits = {});

}  // namespace cleanmap::api

// What the router sees of a request cpp-httplib parsed: header names in lower case, query
// parameters and the body (multipart bodies raw: the router splits them, api/multipart.h).
#pragma once

#include "api/api_types.h"

namespace httplib {
struct Request;
}

namespace cleanmap::api {

// Where the HTTP server keeps a multipart Content-Type while cpp-httplib reads the body raw
// (http_server.cc); ToApiRequest restores it as content-type.
inline constexpr char kRawMultipartHeader[] = "Cleanmap-Raw-Multipart-Content-Type";

ApiRequest ToApiRequest(const httplib::Request& request);

}  // namespace cleanmap::api

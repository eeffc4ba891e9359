#include "api/problem_types.h"

#include <algorithm>

namespace cleanmap::api {

const std::vector<ProblemType>& ProblemTypes() {
  static const std::vector<ProblemType> kTypes = {
      {"invalid-input", 400, "Bad request",
       "A parameter or the body is malformed or out of range; detail names it. Fix the request."},
      {"malformed-request", 400, "Bad request",
       "The HTTP request itself could not be read unambiguously (framing, header syntax). The "
       "connection is closed."},
      {"missing-token", 401, "Unauthorized",
       "No Authorization: Bearer header. Ask the server's operator for a token (cleanmap token "
       "create)."},
      {"invalid-token", 401, "Unauthorized",
       "The bearer token is unknown or was revoked. Ask the server's operator for a new one."},
      {"forbidden-role", 403, "Forbidden",
       "The token's role may not do this (viewers read, operators manage, robots write missions)."},
      {"out-of-scope", 403, "Forbidden",
       "The token is scoped to other sites, or acts for another robot than the mission's."},
      {"not-found", 404, "Not found", "No such route, or nothing stored under this name."},
      {"site-not-found", 404, "Not found", "No site has this id. GET /api/v1/sites lists them."},
      {"mission-not-found", 404, "Not found",
       "No mission has this id (at this site). GET /api/v1/sites/{site}/missions lists them."},
      {"zone-not-found", 404, "Not found",
       "The site has no zone of this name. GET /api/v1/sites/{site}/zones lists them."},
      {"model-not-found", 404, "Not found", "No stored model has this version."},
      {"floor-image-not-found", 404, "Not found",
       "The site keeps no floor image of this id: it never kept one, or deleted it when its "
       "time (floor_image_days) was up. GET /api/v1/sites/{site}/floor-images lists those kept."},
      {"feed-not-found", 404, "Not found",
       "No calendar feed has this name or address; it may have been revoked. An operator makes "
       "a new one (POST /api/v1/sites/{site}/calendar-feeds)."},
      {"static-map-not-found", 404, "Not found",
       "The site has no static map yet: it is built from the lidar frames of its missions."},
      {"layer-not-found", 404, "Not found", "No layer has this name; detail lists the layers."},
      {"method-not-allowed", 405, "Method not allowed",
       "The route exists but not with this method; the Allow header lists those it takes."},
      {"request-timeout", 408, "Request timeout",
       "The request did not arrive in time or too slowly. The connection is closed."},
      {"conflict", 409, "Conflict", "The request contradicts what is stored."},
      {"site-exists", 409, "Conflict", "A site with this id exists already."},
      {"site-fixed", 409, "Conflict",
       "A site's time zone, cell size and slot length cannot change: its layers are stored in "
       "them. Create a new site instead."},
      {"mission-ended", 409, "Conflict",
       "The mission has ended: its data is in the site's layers. Start a new mission, or "
       "re-import the mission's log to change it."},
      {"mission-other-site", 409, "Conflict",
       "A mission with this id exists at another site. Choose another id."},
      {"track-point-exists", 409, "Conflict",
       "The track already has a point at this time with another position."},
      {"payload-too-large", 413, "Payload too large",
       "The body is larger than this route accepts; detail gives the limit."},
      {"uri-too-long", 414, "URI too long", "The request target is longer than the server reads."},
      {"unsupported-media-type", 415, "Unsupported media type",
       "The body's Content-Type is not one this route reads; detail lists those it does."},
      {"too-many-cells", 422, "Too many cells",
       "The grid asked for is larger than one answer holds. Ask for a smaller bbox."},
      {"headers-too-large", 431, "Request headers too large",
       "The request's headers are longer or more numerous than the server reads."},
      {"internal-error", 500, "Internal error",
       "The server hit an unexpected error; its log says more. Nothing of the request was "
       "stored."},
      {"detector-unavailable", 503, "Detector unavailable",
       "A detector's model could not be loaded; the server's operator must fix its files."},
      {"storage-unavailable", 503, "Storage unavailable",
       "The database failed (disk full, locked, I/O error); nothing of the request was stored. "
       "Retry later."},
      {"not-ready", 503, "Not ready", "The server cannot serve writes yet; detail says why."},
      {"server-busy", 503, "Service unavailable",
       "The server has as many connections open as it takes. Retry after Retry-After seconds."},
      {"http-version-not-supported", 505, "HTTP version not supported",
       "Only HTTP/1.0 and HTTP/1.1 are served."},
  };
  return kTypes;
}

const ProblemType* FindProblemType(std::string_view name) {
  const auto& types = ProblemTypes();
  const auto it = std::find_if(types.begin(), types.end(),
                               [name](const ProblemType& t) { return name == t.name; });
  return it == types.end() ? nullptr : &*it;
}

const char* DefaultProblemName(int status) {
  switch (status) {
    case 400:
      return "invalid-input";
    case 401:
      return "missing-token";
    case 403:
      return "forbidden-role";
    case 404:
      return "not-found";
    case 405:
      return "method-not-allowed";
    case 408:
      return "request-timeout";
    case 409:
      return "conflict";
    case 413:
      return "payload-too-large";
    case 414:
      return "uri-too-long";
    case 415:
      return "unsupported-media-type";
    case 422:
      return "too-many-cells";
    case 431:
      return "headers-too-large";
    case 503:
      return "storage-unavailable";
    case 505:
      return "http-version-not-supported";
    default:
      return "internal-error";
  }
}

std::string ProblemTypeUri(std::string_view name) {
  return "/api/v1/problems/" + std::string(name);
}

}  // namespace cleanmap::api

// Matches requests to routes, checks the caller's role and the body size, runs the handler and
// turns every failure into a problem+json response. Patterns are paths with `{name}` segments
// (optionally `{name}.ext`), e.g. /api/v1/sites/{site}/heatmaps/{layer}.png.
#pragma once

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "api/access_log.h"
#include "api/api_types.h"

namespace cleanmap::api {

class Metrics;
class TokenAuthenticator;

using RouteHandler = std::function<ApiResponse(const ApiRequest&)>;

struct Route {
  std::string method;
  std::string pattern;
  std::set<Role> roles;       // empty: open to anyone
  size_t max_body_bytes = 0;  // 0: the router's default
  RouteHandler handler;
};

// Who a mission belongs to, for the token scopes (Principal::MayTouchSite, MayWriteFor).
struct MissionOwner {
  std::string site;
  std::string robot;
};
using MissionOwnerLookup = std::function<std::optional<MissionOwner>(const std::string& mission)>;

class Router {
 public:
  Router(TokenAuthenticator* auth, Metrics* metrics, size_t default_max_body_bytes);
  // Lets scoped tokens be checked against the mission a path names. Without it, only {site}
  // path parameters are checked.
  void SetMissionOwnerLookup(MissionOwnerLookup lookup) { mission_owner_ = std::move(lookup); }
  // Every answer, refusals from the head included, gets a line there (null: none).
  void SetAccessLog(AccessLog* log) { access_log_ = log; }
  AccessLog* access_log() const { return access_log_; }

  void Add(Route route);
  const std::vector<Route>& routes() const { return routes_; }

  // The body limit that applies to a request, before its body is read (413 early).
  size_t MaxBodyFor(const std::string& method, const std::string& path) const;

  // The answer a request gets from its request line and headers alone, before its body is read:
  // 404 or 405 for no route, 401 or 403 for a token that may not call it. nullopt: read the body
  // (up to MaxBodyFor) and Dispatch.
  std::optional<ApiResponse> RefuseBeforeBody(ApiRequest request) const;
  ApiResponse Dispatch(ApiRequest request) const;

 private:
  // 403 unless the caller's scopes cover the site and mission the path names (a write to a
  // mission: also its robot).
  void CheckScopes(const Route& route, const ApiRequest& request) const;
  // 404, or 405 with the methods the path does allow.
  ApiResponse Unmatched(const ApiRequest& request, bool path_known) const;
  // Counts the answer in the metrics and writes its access-log line.
  void Observe(const Route* route, const ApiRequest& request, const ApiResponse& response,
               double seconds) const;
  const Route* Match(const std::string& method, const std::string& path,
                     std::map<std::string, std::string>* params, bool* path_known) const;

  TokenAuthenticator* auth_;
  Metrics* metrics_;
  size_t default_max_body_bytes_;
  std::vector<Route> routes_;
  MissionOwnerLookup mission_owner_;
  AccessLog* access_log_ = nullptr;
};

}  // namespace cleanmap::api

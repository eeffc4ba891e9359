#include "api/router.h"

#include <cctype>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string_view>

#include "api/auth.h"
#include "api/metrics.h"
#include "api/multipart.h"
#include "common/errors.h"

namespace cleanmap::api {
namespace {

std::vector<std::string_view> Split(std::string_view path) {
  std::vector<std::string_view> parts;
  size_t start = 1;  // paths start with '/'
  while (start <= path.size()) {
    const size_t end = path.find('/', start);
    parts.push_back(path.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parts;
}

bool MatchSegment(std::string_view pattern, std::string_view segment,
                  std::map<std::string, std::string>* params) {
  if (pattern.empty() || pattern.front() != '{') return pattern == segment;
  const size_t close = pattern.find('}');
  const std::string name(pattern.substr(1, close - 1));
  const std::string_view suffix = pattern.substr(close + 1);
  if (segment.size() <= suffix.size() || segment.substr(segment.size() - suffix.size()) != suffix) {
    return false;
  }
  (*params)[name] = std::string(segment.substr(0, segment.size() - suffix.size()));
  return true;
}

}  // namespace

namespace {

size_t BodyBytes(const ApiRequest& r) {
  size_t bytes = r.body.size();
  for (const auto& [name, part] : r.parts) bytes += part.content.size();
  return bytes;
}

}  // namespace

Router::Router(TokenAuthenticator* auth, Metrics* metrics, size_t default_max_body_bytes)
    : auth_(auth), metrics_(metrics), default_max_body_bytes_(default_max_body_bytes) {}

void Router::Add(Route route) {
  if (route.max_body_bytes == 0) route.max_body_bytes = default_max_body_bytes_;
  routes_.push_back(std::move(route));
}

const Route* Router::Match(const std::string& method, const std::string& path,
                           std::map<std::string, std::string>* params, bool* path_known) const {
  const auto parts = Split(path);
  *path_known = false;
  for (const Route& route : routes_) {
    const auto pattern = Split(route.pattern);
    if (pattern.size() != parts.size()) continue;
    std::map<std::string, std::string> found;
    bool ok = true;
    for (size_t k = 0; k < parts.size() && ok; ++k) ok = MatchSegment(pattern[k], parts[k], &found);
    if (!ok) continue;
    *path_known = true;
    // HEAD is GET without the body (httplib leaves the body out).
    if (route.method != method && !(method == "HEAD" && route.method == "GET")) continue;
    *params = std::move(found);
    return &route;
  }
  return nullptr;
}

size_t Router::MaxBodyFor(const std::string& method, const std::string& path) const {
  std::map<std::string, std::string> params;
  bool known = false;
  const Route* route = Match(method, path, &params, &known);
  return route ? route->max_body_bytes : default_max_body_bytes_;
}

namespace {

// Checks the bearer token against the route's roles and names the caller in the request.
// "Bearer " in any case: the scheme is case-insensitive (RFC 7235), the token is not.
bool StartsWithBearerScheme(const std::string& header) {
  static constexpr char kScheme[] = "bearer ";
  if (header.size() < 7) return false;
  for (size_t i = 0; i < 7; ++i) {
    if (std::tolower(static_cast<unsigned char>(header[i])) != kScheme[i]) return false;
  }
  return true;
}

void Authorize(const Route& route, TokenAuthenticator* auth, ApiRequest& request) {
  if (route.roles.empty()) return;
  const auto header = request.Header("authorization");
  if (!header || !StartsWithBearerScheme(*header)) {
    throw ApiError(401, "Unauthorized", "send Authorization: Bearer TOKEN", "missing-token");
  }
  request.principal = auth->Authenticate(header->substr(7));
  if (!request.principal)
    throw ApiError(401, "Unauthorized", "the token is unknown or revoked", "invalid-token");
  if (route.roles.count(request.principal->role)) return;
  std::string allowed;
  for (Role r : route.roles) allowed += (allowed.empty() ? "" : " or ") + std::string(ToString(r));
  throw ApiError(403, "Forbidden",
                 "this needs a token with role " + allowed + "; '" + request.principal->token_name +
                     "' is a " + ToString(request.principal->role) + " token",
                 "forbidden-role");
}

// Multipart bodies arrive raw (api/multipart.h) and are split only for a caller allowed to send
// them; the raw body goes once the parts are split, before the handler runs.
void SplitMultipartBody(ApiRequest& request) {
  const std::string content_type = request.Header("content-type").value_or("");
  if (const auto boundary = MultipartBoundary(content_type); boundary && request.parts.empty()) {
    const std::string raw = std::move(request.body);
    request.body.clear();
    request.parts = ParseMultipartFormData(raw, *boundary);
  } else if (!boundary && IsMultipartFormData(content_type)) {
    throw InvalidInput("multipart/form-data needs a boundary parameter of 1-70 characters");
  }
}

// What the client is told when a handler (or the checks before it) throws.
ApiResponse ProblemFor(const std::exception_ptr& error, const ApiRequest& request) {
  const std::string& path = request.path;
  try {
    std::rethrow_exception(error);
  } catch (const ApiError& e) {
    ApiResponse problem = Problem(e.status(), e.title(), e.what(), path, e.kind());
    // RFC 6750: a request without a token is told the scheme; one with a bad token also why.
    if (e.status() == 401) {
      problem.headers.emplace_back("WWW-Authenticate",
                                   e.kind() == "invalid-token"
                                       ? "Bearer realm=\"cleanmap\", error=\"invalid_token\""
                                       : "Bearer realm=\"cleanmap\"");
    }
    return problem;
  } catch (const InvalidInput& e) {
    return Problem(400, "Bad request", e.what(), path, e.kind());
  } catch (const NotFound& e) {
    return Problem(404, "Not found", e.what(), path, e.kind());
  } catch (const Conflict& e) {
    return Problem(409, "Conflict", e.what(), path, e.kind());
  } catch (const ModelUnavailable& e) {
    return Problem(503, "Detector unavailable", e.what(), path, "detector-unavailable");
  } catch (const StorageError& e) {
    std::cerr << "cleanmap: storage error on " << request.method << " " << path << ": " << e.what()
              << "\n";
    return Problem(503, "Storage unavailable", e.what(), path, "storage-unavailable");
  } catch (const std::exception& e) {
    std::cerr << "cleanmap: internal error on " << request.method << " " << path << ": " << e.what()
              << "\n";
  } catch (...) {
    std::cerr << "cleanmap: internal error on " << request.method << " " << path << "\n";
  }
  return Problem(500, "Internal error", "the server hit an unexpected error", path,
                 "internal-error");
}

}  // namespace

ApiResponse Router::Unmatched(const ApiRequest& request, bool path_known) const {
  if (!path_known) return Problem(404, "Not found", "no route for " + request.path, request.path);
  std::string allowed;
  for (const Route& r : routes_) {
    std::map<std::string, std::string> ignored;
    bool known = false;
    if (Match(r.method, request.path, &ignored, &known) == &r) {
      allowed += (allowed.empty() ? "" : ", ") + r.method;
    }
  }
  ApiResponse response =
      Problem(405, "Method not allowed", request.method + " is not allowed here; use " + allowed,
              request.path);
  response.headers.emplace_back("Allow", allowed);
  return response;
}

void Router::CheckScopes(const Route& route, const ApiRequest& request) const {
  if (!request.principal) return;
  const Principal& who = *request.principal;
  const auto forbid = [&who](const std::string& why) {
    throw ApiError(403, "Forbidden", "token '" + who.token_name + "' " + why, "out-of-scope");
  };
  if (const auto site = request.path_params.find("site");
      site != request.path_params.end() && !who.MayTouchSite(site->second)) {
    forbid("is scoped to other sites than '" + site->second + "'");
  }
  const auto mission = request.path_params.find("mission");
  const bool writes = route.method != "GET";
  const bool scoped =
      !who.sites.empty() || (writes && who.role == Role::kRobot && !who.robot.empty());
  if (mission == request.path_params.end() || !mission_owner_ || !scoped) return;
  const auto owner = mission_owner_(mission->second);
  if (!owner) return;  // the handler answers 404
  if (!who.MayTouchSite(owner->site)) {
    forbid("is scoped to other sites than mission '" + mission->second + "''s");
  }
  if (writes && !who.MayWriteFor(owner->robot)) {
    forbid("acts for robot '" + who.robot + "'; mission '" + mission->second +
           "' belongs to robot '" + owner->robot + "'");
  }
}

std::optional<ApiResponse> Router::RefuseBeforeBody(ApiRequest request) const {
  bool path_known = false;
  const Route* route = Match(request.method, request.path, &request.path_params, &path_known);
  std::optional<ApiResponse> refusal;
  try {
    if (route == nullptr) {
      refusal = Unmatched(request, path_known);
    } else {
      Authorize(*route, auth_, request);
      CheckScopes(*route, request);
    }
  } catch (...) {
    refusal = ProblemFor(std::current_exception(), request);
  }
  if (refusal) Observe(route, request, *refusal, 0.0);
  return refusal;
}

ApiResponse Router::Dispatch(ApiRequest request) const {
  const auto started = std::chrono::steady_clock::now();
  bool path_known = false;
  const Route* route = Match(request.method, request.path, &request.path_params, &path_known);
  ApiResponse response;
  try {
    if (route == nullptr) {
      response = Unmatched(request, path_known);
    } else if (BodyBytes(request) > route->max_body_bytes) {
      response = Problem(413, "Payload too large",
                         "the body has " + std::to_string(BodyBytes(request)) +
                             " bytes; this route accepts at most " +
                             std::to_string(route->max_body_bytes));
    } else {
      Authorize(*route, auth_, request);
      CheckScopes(*route, request);
      SplitMultipartBody(request);
      response = route->handler(request);
    }
  } catch (...) {
    response = ProblemFor(std::current_exception(), request);
  }
  Observe(route, request, response,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  return response;
}

void Router::Observe(const Route* route, const ApiRequest& request, const ApiResponse& response,
                     double seconds) const {
  const std::string pattern = route ? route->pattern : "unmatched";
  if (metrics_ != nullptr) {
    metrics_->RecordRequest(pattern, request.method, response.status, seconds);
  }
  if (access_log_ == nullptr) return;
  AccessLogEntry entry{request.method,
                       pattern,
                       response.status,
                       response.body.size(),
                       seconds,
                       request.principal ? request.principal->token_name : "",
                       ""};
  if (response.status >= 500) {
    const auto problem = nlohmann::json::parse(response.body, nullptr, false);
    if (problem.is_object()) entry.cause = problem.value("detail", "");
  }
  access_log_->Record(entry);
}

}  // namespace cleanmap::api

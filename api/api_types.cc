#include "api/api_types.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "api/problem_types.h"

namespace cleanmap::api {

const char* ToString(Role role) {
  switch (role) {
    case Role::kRobot:
      return "robot";
    case Role::kOperator:
      return "operator";
    case Role::kViewer:
      return "viewer";
    case Role::kFeed:
      return "feed";
  }
  return "viewer";
}

std::optional<Role> ParseRole(const std::string& text) {
  if (text == "robot") return Role::kRobot;
  if (text == "operator") return Role::kOperator;
  if (text == "viewer") return Role::kViewer;
  if (text == "feed") return Role::kFeed;
  return std::nullopt;
}

std::optional<std::string> ApiRequest::Query(const std::string& name) const {
  const auto it = query.find(name);
  if (it == query.end()) return std::nullopt;
  return it->second;
}

std::optional<std::string> ApiRequest::Header(const std::string& lower_case_name) const {
  const auto it = headers.find(lower_case_name);
  if (it == headers.end()) return std::nullopt;
  return it->second;
}

namespace {

// A detail may quote what the client sent (a CSV field, a file's first line): at most this much
// of it is echoed, so an answer never grows with the input that caused it.
constexpr size_t kMaxDetailBytes = 1024;

std::string Bounded(const std::string& detail) {
  if (detail.size() <= kMaxDetailBytes) return detail;
  return detail.substr(0, kMaxDetailBytes) + "... (" + std::to_string(detail.size()) +
         " bytes in all)";
}

}  // namespace

bool Principal::MayTouchSite(const std::string& site) const {
  return sites.empty() || std::find(sites.begin(), sites.end(), site) != sites.end();
}

bool Principal::MayWriteFor(const std::string& mission_robot) const {
  return role != Role::kRobot || robot.empty() || robot == mission_robot;
}

ApiResponse Problem(int status, const std::string& title, const std::string& detail,
                    const std::string& instance, const std::string& kind) {
  const std::string name = kind.empty() ? DefaultProblemName(status) : kind;
  nlohmann::json j = {{"type", ProblemTypeUri(name)},
                      {"title", title},
                      {"status", status},
                      {"detail", Bounded(detail)}};
  if (!instance.empty()) j["instance"] = Bounded(instance);
  ApiResponse r;
  r.status = status;
  r.content_type = "application/problem+json";
  // Invalid UTF-8 from a client (a percent-decoded path) is replaced, never a throw.
  r.body = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

}  // namespace cleanmap::api

// Requests and responses as the route handlers see them: plain structs, so every handler can be
// tested without a socket. http_server.cc is the only file that knows cpp-httplib.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cleanmap::api {

// A feed token is good for one site's calendar feed (schedule_routes.cc) and nothing else.
enum class Role { kRobot, kOperator, kViewer, kFeed };
const char* ToString(Role role);
std::optional<Role> ParseRole(const std::string& text);

struct Principal {
  std::string token_name;
  Role role = Role::kViewer;
  std::string robot;               // a robot token's robot (empty: acts for any robot)
  std::vector<std::string> sites;  // the sites it may touch (empty: all)

  bool MayTouchSite(const std::string& site) const;
  // Whether it may write to a mission of `mission_robot`: not a robot token, or one acting for
  // any robot or for this one.
  bool MayWriteFor(const std::string& mission_robot) const;
};

// One field of a multipart/form-data body.
struct FormPart {
  std::string filename;
  std::string content_type;
  std::string content;
};

struct ApiRequest {
  std::string method;  // GET, POST, DELETE, ...
  std::string path;    // without the query string
  std::multimap<std::string, std::string> query;
  std::map<std::string, std::string> headers;  // names in lower case
  std::string body;                            // empty for multipart/form-data...
  std::map<std::string, FormPart> parts;       // ...whose fields are here, by name
  // Filled by the router:
  std::map<std::string, std::string> path_params;
  std::optional<Principal> principal;

  std::optional<std::string> Query(const std::string& name) const;
  std::optional<std::string> Header(const std::string& lower_case_name) const;
};

struct ApiResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

// Thrown by handlers for anything the client should hear about with a given status.
class ApiError : public std::runtime_error {
 public:
  // `kind` names its problem type (api/problem_types.h); empty: the status's default.
  ApiError(int status, std::string title, const std::string& detail, std::string kind = "")
      : std::runtime_error(detail),
        status_(status),
        title_(std::move(title)),
        kind_(std::move(kind)) {}
  int status() const { return status_; }
  const std::string& title() const { return title_; }
  const std::string& kind() const { return kind_; }

 private:
  int status_;
  std::string title_;
  std::string kind_;
};

// An RFC 9457 problem document: application/problem+json with type, title, status and detail.
// `kind` is a name from api/problem_types.h; empty: the status's default type.
ApiResponse Problem(int status, const std::string& title, const std::string& detail,
                    const std::string& instance = "", const std::string& kind = "");

}  // namespace cleanmap::api

// An ApiRequest as the HTTP front-end would hand it to the router: the target's path and query
// split, the token as a bearer header. For tests that call routes without sockets.
#pragma once

#include <sstream>
#include <string>

#include "api/api_types.h"

namespace cleanmap::testing {

inline api::ApiRequest MakeRequest(const std::string& method, const std::string& target,
                                   const std::string& token, const std::string& body = "",
                                   const std::string& type = "application/json") {
  api::ApiRequest r;
  r.method = method;
  const size_t q = target.find('?');
  r.path = target.substr(0, q);
  if (q != std::string::npos) {
    std::stringstream query(target.substr(q + 1));
    std::string pair;
    while (std::getline(query, pair, '&')) {
      const size_t eq = pair.find('=');
      r.query.emplace(pair.substr(0, eq), eq == std::string::npos ? "" : pair.substr(eq + 1));
    }
  }
  if (!token.empty()) r.headers["authorization"] = "Bearer " + token;
  if (!body.empty()) r.headers["content-type"] = type;
  r.body = body;
  return r;
}

}  // namespace cleanmap::testing

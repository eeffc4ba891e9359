#include "api/httplib_request.h"

#include <httplib.h>

#include <algorithm>
#include <cctype>

namespace cleanmap::api {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

ApiRequest ToApiRequest(const httplib::Request& req) {
  ApiRequest request;
  request.method = req.method;
  request.path = req.path;
  for (const auto& [name, value] : req.params) request.query.emplace(name, value);
  for (const auto& [name, value] : req.headers) request.headers.emplace(Lower(name), value);
  if (const auto raw = request.headers.find(Lower(kRawMultipartHeader));
      raw != request.headers.end()) {
    request.headers["content-type"] = raw->second;
    request.headers.erase(raw);
  }
  request.body = req.body;
  return request;
}

}  // namespace cleanmap::api

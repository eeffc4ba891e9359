// The problem types of cleanmap's RFC 9457 answers: a short stable name per kind of failure
// ("mission-ended"), so a client acts on `type` instead of parsing `detail`. The `type` member is
// the relative URI /api/v1/problems/NAME; GET on it answers the entry below. The OpenAPI
// document lists the same names (routes_test checks both ways).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace cleanmap::api {

struct ProblemType {
  const char* name;
  int status;
  const char* title;
  const char* description;  // what it means and what the client can do
};

// Every type the server answers with.
const std::vector<ProblemType>& ProblemTypes();

// The entry for `name`, or null.
const ProblemType* FindProblemType(std::string_view name);

// The type a status gets when the code that refused the request named none.
const char* DefaultProblemName(int status);

// "/api/v1/problems/" + name.
std::string ProblemTypeUri(std::string_view name);

}  // namespace cleanmap::api

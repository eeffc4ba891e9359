// `cleanmap ARGS...` run in this process, as a user would run it: its exit code and what it
// printed.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "server/cli.h"

namespace cleanmap::testing {

struct CliRun {
  int rc = 0;
  std::string out, err;
};

inline CliRun RunCleanmap(const std::vector<std::string>& args) {
  std::ostringstream o, e;
  const int rc = server::RunCli(args, o, e);
  return {rc, o.str(), e.str()};
}

}  // namespace cleanmap::testing

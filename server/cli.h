// The `cleanmap` command line: one function per subcommand, all reading and writing through the
// map store. Returns the process exit code; prints results on `out` and errors on `err`.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace cleanmap::server {

int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace cleanmap::server

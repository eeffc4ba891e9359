// `cleanmap sim`: mission logs of a robot cleaning a generated site, with the truth beside them
// (sim/mission_simulator.h).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace cleanmap::server {

int SimCommand(const std::vector<std::string>& args, std::ostream& out);

}  // namespace cleanmap::server

// `cleanmap sim`: mission logs of a robot cleaning a generated site, with the truth beside them
// (sim/mission_simulator.h).
#pragma once

#include <vector>

#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> SimCommands();

}  // namespace cleanmap::server

// `cleanmap replay`: recorded missions through the one ingest pipeline (pipeline/replay.h).
#pragma once

#include <vector>

#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> ReplayCommands();

}  // namespace cleanmap::server

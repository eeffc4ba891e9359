// `cleanmap track` and `eval-tracks`: the multi-person tracker on detection files, scored with
// CLEAR-MOT.
#pragma once

#include <vector>

#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> TrackingCommands();

}  // namespace cleanmap::server

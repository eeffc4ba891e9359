// `cleanmap detect-rgbd`: the forward RGB-D camera's people detectors from files.
#pragma once

#include <vector>

#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> RgbdCommands();

}  // namespace cleanmap::server

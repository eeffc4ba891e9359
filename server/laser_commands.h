// `cleanmap train-legs` and `cleanmap detect-legs`: the 2D-laser leg detector from files.
#pragma once

#include <vector>

#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> LaserCommands();

}  // namespace cleanmap::server

// `cleanmap detect-floor` and `cleanmap eval-dirt`: the floor RGB-D pipeline from files.
#pragma once

#include <vector>

#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> FloorCommands();

}  // namespace cleanmap::server

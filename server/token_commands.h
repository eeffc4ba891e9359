// `cleanmap token create|revoke|list`: the API's bearer tokens. A token is printed once, at
// creation; the store keeps only its hash.
#pragma once

#include <vector>

#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> TokenCommands();

}  // namespace cleanmap::server

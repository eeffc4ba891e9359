// `cleanmap site create|list`, `import`, `layer`, `heatmap` and `demo`: sites and their layers
// through the map store.
#pragma once

#include <vector>

#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> SiteCommands();

}  // namespace cleanmap::server

// `cleanmap export-map`: the site's static map for ROS map_server (map.yaml + map.pgm) and the
// OctoMap itself (site.bt).
#pragma once

#include <vector>

#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> MapCommands();

}  // namespace cleanmap::server

// `cleanmap export-map`: the site's static map for ROS map_server (map.yaml + map.pgm) and the
// OctoMap itself (site.bt).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace cleanmap::server {

int ExportMapCommand(const std::vector<std::string>& args, std::ostream& out);

}  // namespace cleanmap::server

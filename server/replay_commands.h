// `cleanmap replay`: recorded missions through the one ingest pipeline (pipeline/replay.h).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace cleanmap::server {

int ReplayCommand(const std::vector<std::string>& args, std::ostream& out);

}  // namespace cleanmap::server

// `cleanmap detect-floor` and `cleanmap eval-dirt`: the floor RGB-D pipeline from files.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace cleanmap::server {

int DetectFloorCommand(const std::vector<std::string>& args, std::ostream& out);
int EvalDirtCommand(const std::vector<std::string>& args, std::ostream& out);

}  // namespace cleanmap::server

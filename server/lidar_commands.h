// `cleanmap detect-humans`, `train-svm` and `eval-detector`: the 3D-lidar human detector on cloud
// files.
#pragma once

#include <vector>

#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> LidarCommands();

}  // namespace cleanmap::server

// `cleanmap detect-floor` and `cleanmap eval-dirt`: the floor RGB-D pipeline from files.
#pragma once

#include <vector>

#include "perception/floor/floor_types.h"
#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> FloorCommands();

// --intrinsics fx,fy,cx,cy (pixels); InvalidInput for anything else.
perception::CameraIntrinsics ParseIntrinsics(const std::string& text);

}  // namespace cleanmap::server

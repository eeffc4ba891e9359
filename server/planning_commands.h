// `cleanmap eval-presence`: how well the presence models predict held-out days of a site.
// `cleanmap report`: the day's mission reports of a site as files, for a nightly job.
#pragma once

#include <vector>

#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> PlanningCommands();

}  // namespace cleanmap::server

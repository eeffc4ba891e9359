// `cleanmap eval-presence`: how well the presence models predict held-out days of a site.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace cleanmap::server {

int EvalPresenceCommand(const std::vector<std::string>& args, std::ostream& out);

}  // namespace cleanmap::server

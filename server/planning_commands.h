// `cleanmap eval-presence`: how well the presence models predict held-out days of a site.
// `cleanmap report`: the day's mission reports of a site as files, for a nightly job.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace cleanmap::server {

int EvalPresenceCommand(const std::vector<std::string>& args, std::ostream& out);
int ReportCommand(const std::vector<std::string>& args, std::ostream& out);

}  // namespace cleanmap::server

// `cleanmap backup`: a checked copy of a database, safe while the server runs.
// `cleanmap restore`: puts a backup back (with the server stopped).
#pragma once

#include <vector>

#include "server/command_line.h"

namespace cleanmap::server {

std::vector<CommandSpec> BackupCommands();

}  // namespace cleanmap::server

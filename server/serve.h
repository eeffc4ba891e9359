// `cleanmap serve`: opens the store, builds the API and serves HTTP until SIGTERM or SIGINT,
// then stops taking connections, lets in-flight requests finish (their writes are committed
// before they are answered) and returns 0.
#pragma once

#include <ostream>
#include <vector>

#include "server/command_line.h"
#include "server/server_config.h"

namespace cleanmap::server {

int Serve(const ServerConfig& config, std::ostream& out);

std::vector<CommandSpec> ServeCommands();  // `cleanmap serve`

}  // namespace cleanmap::server

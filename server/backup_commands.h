// `cleanmap backup`: a checked copy of a database, safe while the server runs.
// `cleanmap restore`: puts a backup back (with the server stopped).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace cleanmap::server {

int BackupCommand(const std::vector<std::string>& args, std::ostream& out);
int RestoreCommand(const std::vector<std::string>& args, std::ostream& out);

}  // namespace cleanmap::server

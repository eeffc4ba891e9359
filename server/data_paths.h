// Where the files cleanmap ships live: the lidar and leg models, the tablet page and the demo
// data. An installed binary finds them under its prefix (PREFIX/bin/cleanmap ->
// PREFIX/share/cleanmap/); a binary run from its build tree finds them in the source tree it was
// built from. Never the working directory: `cleanmap serve` and `replay` work from anywhere.
#pragma once

#include <filesystem>
#include <string>

namespace cleanmap::server {

std::filesystem::path DataRoot();

// A shipped file's path (relative to the data root, e.g. "data/models/legs/leg_forest.yml.gz")
// as an absolute path; an absolute `path` is returned as it is.
std::string ShippedPath(const std::string& path);

}  // namespace cleanmap::server

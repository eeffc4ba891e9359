// `cleanmap train-legs` and `cleanmap detect-legs`: the 2D-laser leg detector from files.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace cleanmap::server {

int TrainLegsCommand(const std::vector<std::string>& args, std::ostream& out);
int DetectLegsCommand(const std::vector<std::string>& args, std::ostream& out);

}  // namespace cleanmap::server

// The `cleanmap` executable: see cli.cc for the subcommands.
#include <iostream>
#include <string>
#include <vector>

#include "common/heap_tuning.h"
#include "server/cli.h"

int main(int argc, char** argv) {
  cleanmap::KeepFreedMemoryForReuse();
  std::vector<std::string> args(argv + 1, argv + argc);
  return cleanmap::server::RunCli(args, std::cout, std::cerr);
}

// Running the Node.js scripts of tests/web (the browser test, the API contract) from a test: the
// source tree they live in, and a shell command's exit status with everything it printed.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace cleanmap::testing {

// The project root (CTest sets CLEANMAP_SOURCE_DIR; tests run from there anyway).
inline std::string SourceDir() {
  const char* dir = std::getenv("CLEANMAP_SOURCE_DIR");
  return dir != nullptr ? dir : ".";
}

// The command's exit status with its stdout and stderr appended to `output` (-1 if it did not
// run or exit).
inline int RunCommand(const std::string& command, std::string* output) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::array<char, 4096> buffer;
  size_t got = 0;
  while ((got = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    output->append(buffer.data(), got);
  }
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace cleanmap::testing

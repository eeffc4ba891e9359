// Progress of a long command (replay, sim) on the terminal: what is done of the total, the rate
// and the time left. On a terminal one line is redrawn; into a file or pipe, a line per 10 %.
#pragma once

#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>

namespace cleanmap {

class Progress {
 public:
  // `unit` names what is counted ("frames", "s simulated").
  Progress(std::ostream& out, bool bar, std::string name, size_t total, std::string unit);
  void Update(size_t done);

 private:
  using SteadyClock = std::chrono::steady_clock;
  std::ostream& out_;
  bool bar_;
  std::string name_, unit_;
  size_t total_;
  SteadyClock::time_point start_ = SteadyClock::now(), last_{};
  int last_decile_ = -1;
};

}  // namespace cleanmap

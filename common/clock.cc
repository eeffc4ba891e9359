#include "common/clock.h"

#include <chrono>

namespace cleanmap {

double SystemClock::Now() const {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::shared_ptr<const Clock> DefaultClock() {
  static const auto clock = std::make_shared<const SystemClock>();
  return clock;
}

}  // namespace cleanmap

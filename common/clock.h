// Where "now" comes from. Code that needs the current time takes a Clock, so that tests can set
// it (FakeClock) instead of depending on when they run.
#pragma once

#include <atomic>
#include <memory>

namespace cleanmap {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual double Now() const = 0;  // UTC seconds since the Unix epoch
};

class SystemClock final : public Clock {
 public:
  double Now() const override;
};

// The process's system clock, for defaults.
std::shared_ptr<const Clock> DefaultClock();

// Stands still until told otherwise; safe to read from several threads.
class FakeClock final : public Clock {
 public:
  explicit FakeClock(double now) : now_(now) {}
  double Now() const override { return now_.load(); }
  void Set(double now) { now_.store(now); }
  void Advance(double seconds) { now_.store(now_.load() + seconds); }

 private:
  std::atomic<double> now_;
};

}  // namespace cleanmap

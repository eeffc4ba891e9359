#include "common/clock.h"

#include <gtest/gtest.h>

namespace cleanmap {
namespace {

TEST(ClockTest, FakeClockStandsStillUntilMoved) {
  FakeClock clock(1'700'000'000.0);
  EXPECT_EQ(clock.Now(), 1'700'000'000.0);
  clock.Advance(90.5);
  EXPECT_EQ(clock.Now(), 1'700'000'090.5);
  clock.Set(12.0);
  EXPECT_EQ(clock.Now(), 12.0);
}

TEST(ClockTest, SystemClockIsAfter2025AndDoesNotGoBack) {
  const auto clock = DefaultClock();
  const double a = clock->Now(), b = clock->Now();
  EXPECT_GT(a, 1'735'689'600.0);  // 2025-01-01
  EXPECT_GE(b, a);
}

}  // namespace
}  // namespace cleanmap

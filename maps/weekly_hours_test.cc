#include "maps/weekly_hours.h"

#include <gtest/gtest.h>

#include "common/errors.h"

namespace cleanmap::maps {
namespace {

constexpr double kHour = 3600.0, kDay = 86400.0;

TEST(WeeklyHoursTest, ParsesRunsOfDaysAndWindowsAndLeavesTheRestClosed) {
  const WeeklyHours h = ParseWeeklyHours({"mon-sat 08:00-21:00", "sun 09:00-13:00"});
  EXPECT_TRUE(h.Contains(8 * kHour));                // Monday 08:00
  EXPECT_FALSE(h.Contains(8 * kHour - 1));           // Monday 07:59:59
  EXPECT_FALSE(h.Contains(21 * kHour));              // the end is not in the window
  EXPECT_TRUE(h.Contains(5 * kDay + 20 * kHour));    // Saturday 20:00
  EXPECT_TRUE(h.Contains(6 * kDay + 12 * kHour));    // Sunday noon
  EXPECT_FALSE(h.Contains(6 * kDay + 14 * kHour));   // Sunday afternoon
  EXPECT_TRUE(h.Contains(7 * kDay + 8.5 * kHour));   // next Monday: the week repeats
  EXPECT_FALSE(h.Contains(-1 * kDay + 14 * kHour));  // the Sunday before
  EXPECT_EQ(FormatWeeklyHours(h),
            (std::vector<std::string>{"mon-sat 08:00-21:00", "sun 09:00-13:00"}));
}

TEST(WeeklyHoursTest, RunsWrapOverTheWeekendAndWindowsMerge) {
  const WeeklyHours h =
      ParseWeeklyHours({"fri-mon 10:00-12:00,11:30-14:00", "wed 06:00-07:00,07:00-08:00"});
  for (int d : {4, 5, 6, 0}) {
    EXPECT_EQ(h.days[static_cast<size_t>(d)], (DailyWindows{{10 * kHour, 14 * kHour}})) << d;
  }
  EXPECT_EQ(h.days[2], (DailyWindows{{6 * kHour, 8 * kHour}}));
  EXPECT_TRUE(h.days[1].empty());
  EXPECT_TRUE(h.days[3].empty());
  // Round trip through the canonical lines, which split the run at the week's start.
  const auto lines = FormatWeeklyHours(h);
  EXPECT_EQ(lines, (std::vector<std::string>{"mon 10:00-14:00", "wed 06:00-08:00",
                                             "fri-sun 10:00-14:00"}));
  EXPECT_EQ(ParseWeeklyHours(lines), h);
}

TEST(WeeklyHoursTest, ANightIsTwoWindowsAndTheDayEndsAt24) {
  const WeeklyHours h = ParseWeeklyHours({"mon 22:00-24:00", "tue 00:00-06:00"});
  EXPECT_TRUE(h.Contains(23.5 * kHour));
  EXPECT_TRUE(h.Contains(kDay + 1 * kHour));
  EXPECT_FALSE(h.Contains(kDay + 6 * kHour));
  EXPECT_EQ(FormatWeeklyHours(AllWeek()), (std::vector<std::string>{"mon-sun 00:00-24:00"}));
}

TEST(WeeklyHoursTest, RejectsWhatIsNotALineOfHours) {
  for (const char* bad :
       {"", "mon", "monday 08:00-12:00", "mon 8:00-12:00", "mon 12:00-08:00", "mon 08:00-12:00,",
        "mon-xyz 08:00-12:00", "mon  08:00-12:00", "mon 08:00-25:00", "sun 09:00-13:00 extra"}) {
    EXPECT_THROW(ParseWeeklyHours({bad}), InvalidInput) << bad;
  }
  EXPECT_TRUE(ParseWeeklyHours({}).Empty());
}

TEST(WeeklyHoursTest, SlotsWithinTakeTheSlotCentre) {
  const WeeklyHours h = ParseWeeklyHours({"mon 08:30-10:00"});
  const std::vector<bool> hourly = SlotsWithin(h, 60);
  ASSERT_EQ(hourly.size(), 168u);
  EXPECT_FALSE(hourly[7]);
  EXPECT_TRUE(hourly[8]);  // 08:30 is its centre
  EXPECT_TRUE(hourly[9]);
  EXPECT_FALSE(hourly[10]);
  EXPECT_FALSE(hourly[24 + 8]);  // Tuesday is closed
}

}  // namespace
}  // namespace cleanmap::maps

#include "maps/local_time.h"

#include <gtest/gtest.h>

namespace cleanmap::maps {
namespace {

TEST(LocalTimeTest, TheLocalDayOfAnInstantFollowsTheSitesZone) {
  // 2026-12-07T23:30:00Z is already Tuesday the 8th in Rome and still Monday in New York.
  const double t = 1796686200;
  const LocalDate rome = LocalDateAt("Europe/Rome", t);
  EXPECT_EQ(rome.year, 2026);
  EXPECT_EQ(rome.month, 12u);
  EXPECT_EQ(rome.day, 8u);
  EXPECT_EQ(rome.weekday, 1);
  const LocalDate new_york = LocalDateAt("America/New_York", t);
  EXPECT_EQ(new_york.day, 7u);
  EXPECT_EQ(new_york.weekday, 0);
}

TEST(LocalTimeTest, AddingDaysCrossesMonthsYearsAndDaylightSaving) {
  const LocalDate eve = *ParseLocalDate("2026-12-31");
  const LocalDate next = AddDays(eve, 1);
  EXPECT_EQ(next.year, 2027);
  EXPECT_EQ(next.month, 1u);
  EXPECT_EQ(next.day, 1u);
  EXPECT_EQ(next.weekday, 4);  // a Friday
  const LocalDate back = AddDays(*ParseLocalDate("2027-03-01"), -1);
  EXPECT_EQ(back.month, 2u);
  EXPECT_EQ(back.day, 28u);
  // The day after the spring change is a whole day away at local midnight, 23 h in UTC.
  const LocalDate change = *ParseLocalDate("2027-03-28");
  EXPECT_EQ(LocalToUtc("Europe/Rome", AddDays(change, 1), 0) - LocalToUtc("Europe/Rome", change, 0),
            23 * 3600);
}

}  // namespace
}  // namespace cleanmap::maps

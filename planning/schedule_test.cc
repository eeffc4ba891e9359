#include "planning/schedule.h"

#include <gtest/gtest.h>

#include "common/errors.h"
#include "common/time_format.h"
#include "maps/local_time.h"

namespace cleanmap::planning {
namespace {

// A site in UTC with zones whose hourly presence is given (the same every day).
SiteModel Site(const std::vector<std::pair<std::string, std::array<double, 24>>>& zones) {
  SiteModel m;
  m.site = {"s", "s", "UTC", 0.2, 60};
  m.slots = maps::SlotScheme("UTC", 60);
  for (const auto& [name, hourly] : zones) {
    ZoneModel z;
    z.zone = {name, {{0, 0}, {1, 0}, {0, 1}}};
    z.cell_count = 1;
    z.by_slot.resize(168);
    for (int slot = 0; slot < 168; ++slot) {
      z.by_slot[static_cast<size_t>(slot)].observed_cells = 1;
      z.by_slot[static_cast<size_t>(slot)].observed_seconds_sum = 3600;
      z.by_slot[static_cast<size_t>(slot)].presence_sum = hourly[static_cast<size_t>(slot % 24)];
    }
    m.zones.push_back(std::move(z));
  }
  return m;
}

std::array<double, 24> Busy(int quiet_from, int quiet_to) {
  std::array<double, 24> a;
  for (int h = 0; h < 24; ++h)
    a[static_cast<size_t>(h)] = h >= quiet_from && h < quiet_to ? 0.1 : 3.0;
  return a;
}

TEST(ScheduleTest, PlacesEachZoneInItsQuietTimeWithoutOverlap) {
  // Both zones are quiet 9-11; "hall" is also quiet 15-16, "aisle" only 9-11.
  auto hall = Busy(9, 11);
  hall[15] = 0.1;
  const SiteModel m = Site({{"hall", hall}, {"aisle", Busy(9, 11)}});
  CleaningRules rules;
  ScheduleRequest q;
  q.date = *maps::ParseLocalDate("2026-12-07");
  q.duration_s = 3600;
  const DaySchedule plan = PlanDay(m, rules, q);
  ASSERT_EQ(plan.windows.size(), 2u);
  EXPECT_TRUE(plan.unscheduled.empty());
  const double day = *ParseRfc3339("2026-12-07T00:00:00Z");
  for (const auto& w : plan.windows) EXPECT_NEAR(w.window.expected_people, 0.1, 1e-9) << w.zone;
  // No overlap, and both in quiet hours (the regret rule gives "aisle" 9-11, not "hall").
  EXPECT_LE(plan.windows[0].window.end, plan.windows[1].window.start);
  EXPECT_GE(plan.windows[0].window.start, day + 9 * 3600);
}

TEST(ScheduleTest, RespectsCleaningHoursAndExclusions) {
  const SiteModel m = Site({{"hall", Busy(0, 24)}});  // quiet all day
  CleaningRules rules;
  rules.hours[0] = {{6 * 3600.0, 8 * 3600.0}, {20 * 3600.0, 22 * 3600.0}};  // Monday
  rules.excluded_daily = {{6 * 3600.0, 7.5 * 3600.0}};
  rules.excluded = {{*ParseRfc3339("2026-12-07T20:00:00Z"), *ParseRfc3339("2026-12-07T21:30:00Z")}};
  ScheduleRequest q;
  q.date = *maps::ParseLocalDate("2026-12-07");  // a Monday
  q.duration_s = 1800;
  const DaySchedule plan = PlanDay(m, rules, q);
  ASSERT_EQ(plan.allowed.size(), 2u);  // 07:30-08:00 and 21:30-22:00
  EXPECT_EQ(FormatRfc3339(plan.allowed[0].first), "2026-12-07T07:30:00Z");
  EXPECT_EQ(FormatRfc3339(plan.allowed[1].first), "2026-12-07T21:30:00Z");
  ASSERT_EQ(plan.windows.size(), 1u);
  EXPECT_EQ(FormatRfc3339(plan.windows[0].window.start), "2026-12-07T07:30:00Z");
  // Closed on Tuesday: nothing to plan.
  rules.hours[1].clear();
  q.date = *maps::ParseLocalDate("2026-12-08");
  const DaySchedule closed = PlanDay(m, rules, q);
  EXPECT_TRUE(closed.windows.empty());
  EXPECT_EQ(closed.unscheduled, std::vector<std::string>{"hall"});
}

TEST(ScheduleTest, ZonesThatDoNotFitAreUnscheduledAndUnknownZonesRejected) {
  const SiteModel m = Site({{"a", Busy(0, 24)}, {"b", Busy(0, 24)}});
  CleaningRules rules;
  rules.hours[0] = {{9 * 3600.0, 10 * 3600.0}};
  ScheduleRequest q;
  q.date = *maps::ParseLocalDate("2026-12-07");
  q.duration_s = 3600;
  const DaySchedule plan = PlanDay(m, rules, q);
  EXPECT_EQ(plan.windows.size(), 1u);
  EXPECT_EQ(plan.unscheduled.size(), 1u);
  q.zones = {"nowhere"};
  EXPECT_THROW(PlanDay(m, rules, q), NotFound);
  q.zones = {};
  q.duration_s = 10;
  EXPECT_THROW(PlanDay(m, rules, q), InvalidInput);
}

TEST(LocalTimeTest, DatesWindowsAndDaylightSaving) {
  EXPECT_FALSE(maps::ParseLocalDate("2026-02-30"));
  EXPECT_FALSE(maps::ParseLocalDate("2026-1-07"));
  EXPECT_EQ(maps::ParseLocalDate("2026-12-13")->weekday, 6);  // a Sunday
  // Europe/Rome springs forward at 02:00 on 2026-03-29: 02:30 does not exist, 03:00 is 01:00Z.
  const maps::LocalDate spring = *maps::ParseLocalDate("2026-03-29");
  EXPECT_EQ(FormatRfc3339(maps::LocalToUtc("Europe/Rome", spring, 2.5 * 3600)),
            "2026-03-29T01:00:00Z");
  EXPECT_EQ(FormatRfc3339(maps::LocalToUtc("Europe/Rome", spring, 86400)), "2026-03-29T22:00:00Z");
  EXPECT_EQ(maps::ParseDailyWindow("06:00-24:00")->second, 86400.0);
  EXPECT_FALSE(maps::ParseDailyWindow("10:00-09:00"));
  EXPECT_FALSE(maps::ParseDailyWindow("10:00"));
  EXPECT_FALSE(maps::ParseDailyWindow("25:00-26:00"));
}

}  // namespace
}  // namespace cleanmap::planning

#include "api/icalendar.h"

#include <gtest/gtest.h>

#include <string>

namespace cleanmap::api {
namespace {

constexpr double kMonday = 1796598000;  // 2026-12-07 00:00 Europe/Rome

planning::DaySchedule Monday() {
  planning::DaySchedule plan;
  plan.date = *maps::ParseLocalDate("2026-12-07");
  plan.day_start = kMonday;
  plan.day_end = kMonday + 86400;
  planning::ScheduledZone aisle;
  aisle.zone = "aisle 7; fruit";
  aisle.window.start = kMonday + 6 * 3600;
  aisle.window.end = aisle.window.start + 1800;
  plan.windows.push_back(aisle);
  plan.unscheduled.push_back("checkout");
  return plan;
}

const CalendarInfo kInfo{"shop", "Supermarket", "Europe/Rome", kMonday + 3600, 42, kMonday - 600};

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(ICalendarTest, AWindowIsAnEventAndAZoneWithoutOneIsATodo) {
  const std::string ics = ScheduleToICalendar(kInfo, {Monday()});
  EXPECT_NE(ics.find("X-WR-CALNAME:Cleaning: Supermarket\r\n"), std::string::npos) << ics;
  EXPECT_NE(ics.find("X-WR-TIMEZONE:Europe/Rome\r\n"), std::string::npos);
  EXPECT_EQ(Count(ics, "BEGIN:VEVENT"), 1u);
  EXPECT_NE(ics.find("UID:shop-20261207-aisle 7\\; fruit@cleanmap\r\n"), std::string::npos);
  EXPECT_NE(ics.find("DTSTART:20261207T050000Z\r\n"), std::string::npos);
  EXPECT_EQ(Count(ics, "BEGIN:VTODO"), 1u);
  EXPECT_NE(ics.find("UID:shop-20261207-checkout-unplaced@cleanmap"), std::string::npos);
  EXPECT_NE(ics.find("X-CLEANMAP-UNSCHEDULED-ZONE:checkout\r\n"), std::string::npos);
  EXPECT_NE(ics.find("DUE:20261207T230000Z\r\n"), std::string::npos);
  // Both components carry what makes a re-plan an update of the same item.
  EXPECT_EQ(Count(ics, "SEQUENCE:42\r\n"), 2u);
  EXPECT_EQ(Count(ics, "LAST-MODIFIED:20261206T225000Z\r\n"), 2u);
  EXPECT_EQ(Count(ics, "DTSTAMP:20261207T000000Z\r\n"), 2u);
}

TEST(ICalendarTest, ASiteWithoutZonesStillGetsAComponentAndLongLinesFold) {
  planning::DaySchedule empty = Monday();
  empty.windows.clear();
  empty.unscheduled.clear();
  CalendarInfo info = kInfo;
  info.site_name = std::string(80, 'x');
  const std::string ics = ScheduleToICalendar(info, {empty, empty});
  EXPECT_EQ(Count(ics, "BEGIN:VTODO"), 1u) << ics;
  EXPECT_EQ(Count(ics, "BEGIN:VEVENT"), 0u);
  EXPECT_NE(ics.find("-no-zones@cleanmap"), std::string::npos);
  for (size_t start = 0; start < ics.size();) {
    const size_t end = ics.find("\r\n", start);
    ASSERT_NE(end, std::string::npos);
    EXPECT_LE(end - start, 75u) << ics.substr(start, end - start);
    start = end + 2;
  }
}

}  // namespace
}  // namespace cleanmap::api

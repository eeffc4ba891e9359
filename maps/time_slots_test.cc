#include "maps/time_slots.h"

#include <gtest/gtest.h>

#include <map>

#include "common/errors.h"
#include "common/time_format.h"

namespace cleanmap::maps {
namespace {

double At(const char* rfc3339) { return ParseRfc3339(rfc3339).value(); }

TEST(SlotSchemeTest, HourlySlotsFollowLocalTimeInWinterAndSummer) {
  const SlotScheme rome("Europe/Rome", 60);
  EXPECT_EQ(rome.slot_count(), 168);
  // Monday 08:30 on Rome's clocks, in CET (UTC+1) and in CEST (UTC+2).
  EXPECT_EQ(rome.Label(rome.SlotAt(At("2026-03-23T07:30:00Z"))), "mon-08");
  EXPECT_EQ(rome.Label(rome.SlotAt(At("2026-07-06T06:30:00Z"))), "mon-08");
  EXPECT_EQ(rome.Label(rome.SlotAt(At("2026-12-13T22:59:59Z"))), "sun-23");
  EXPECT_EQ(rome.Label(rome.SlotAt(At("2026-12-13T23:00:00Z"))), "mon-00");
}

TEST(SlotSchemeTest, SpringForwardSkipsTheMissingLocalHour) {
  const SlotScheme rome("Europe/Rome", 60);
  // 2026-03-29: 02:00 CET jumps to 03:00 CEST at 01:00Z.
  EXPECT_EQ(rome.Label(rome.SlotAt(At("2026-03-29T00:59:59Z"))), "sun-01");
  EXPECT_EQ(rome.Label(rome.SlotAt(At("2026-03-29T01:00:00Z"))), "sun-03");
  EXPECT_DOUBLE_EQ(rome.NextBoundary(At("2026-03-29T00:30:00Z")), At("2026-03-29T01:00:00Z"));
  std::map<std::string, double> seconds;
  rome.ForEachPiece(At("2026-03-28T23:00:00Z"), At("2026-03-29T03:00:00Z"),
                    [&](int slot, double a, double b) { seconds[rome.Label(slot)] += b - a; });
  EXPECT_DOUBLE_EQ(seconds["sun-00"], 3600);
  EXPECT_DOUBLE_EQ(seconds["sun-01"], 3600);
  EXPECT_EQ(seconds.count("sun-02"), 0u);
  EXPECT_DOUBLE_EQ(seconds["sun-03"], 3600);
  EXPECT_DOUBLE_EQ(seconds["sun-04"], 3600);
}

TEST(SlotSchemeTest, FallBackGivesTheRepeatedHourToOneSlot) {
  const SlotScheme rome("Europe/Rome", 60);
  // 2026-10-25: 03:00 CEST falls back to 02:00 CET at 01:00Z; local 02:xx happens twice.
  EXPECT_EQ(rome.Label(rome.SlotAt(At("2026-10-25T00:30:00Z"))), "sun-02");
  EXPECT_EQ(rome.Label(rome.SlotAt(At("2026-10-25T01:30:00Z"))), "sun-02");
  EXPECT_EQ(rome.Label(rome.SlotAt(At("2026-10-25T02:00:00Z"))), "sun-03");
  std::map<std::string, double> seconds;
  double total = 0;
  rome.ForEachPiece(At("2026-10-24T22:00:00Z"), At("2026-10-25T03:00:00Z"),
                    [&](int slot, double a, double b) {
                      seconds[rome.Label(slot)] += b - a;
                      total += b - a;
                    });
  EXPECT_DOUBLE_EQ(seconds["sun-02"], 7200);
  EXPECT_DOUBLE_EQ(seconds["sun-01"], 3600);
  EXPECT_DOUBLE_EQ(total, 5 * 3600);
}

TEST(SlotSchemeTest, SubHourSlotsSplitAtTheOffsetChange) {
  const SlotScheme rome("Europe/Rome", 30);
  EXPECT_EQ(rome.slot_count(), 336);
  EXPECT_EQ(rome.Label(rome.SlotAt(At("2026-10-25T00:45:00Z"))), "sun-02:30");
  EXPECT_EQ(rome.Label(rome.SlotAt(At("2026-10-25T01:00:00Z"))), "sun-02:00");
  EXPECT_DOUBLE_EQ(rome.NextBoundary(At("2026-10-25T00:45:00Z")), At("2026-10-25T01:00:00Z"));
}

TEST(SlotSchemeTest, LabelsRoundTripAndRejectForeignForms) {
  for (int minutes : {60, 30, 120, 15}) {
    const SlotScheme s("UTC", minutes);
    for (int slot = 0; slot < s.slot_count(); ++slot) {
      ASSERT_EQ(s.ParseLabel(s.Label(slot)), slot) << s.Label(slot);
    }
  }
  const SlotScheme hourly("UTC", 60);
  EXPECT_EQ(hourly.ParseLabel("mon-00"), 0);
  EXPECT_EQ(hourly.ParseLabel("sun-23"), 167);
  EXPECT_FALSE(hourly.ParseLabel("mon-24"));
  EXPECT_FALSE(hourly.ParseLabel("xyz-01"));
  EXPECT_FALSE(hourly.ParseLabel("mon-00:00"));
  EXPECT_FALSE(hourly.ParseLabel("mon-1"));
  EXPECT_FALSE(SlotScheme("UTC", 120).ParseLabel("mon-01"));
}

TEST(SlotSchemeTest, RejectsUnknownZonesAndUnevenSlots) {
  EXPECT_THROW(SlotScheme("Mars/Olympus_Mons", 60), InvalidInput);
  EXPECT_THROW(SlotScheme("UTC", 7), InvalidInput);
  EXPECT_THROW(SlotScheme("UTC", 0), InvalidInput);
  EXPECT_THROW(SlotScheme("UTC", 2880), InvalidInput);
}

TEST(SlotSchemeTest, NextBoundaryIsAlwaysLaterAndSlotConstantBefore) {
  const SlotScheme ny("America/New_York", 60);
  double t = At("2026-03-01T00:00:00Z");
  const double end = At("2026-03-15T00:00:00Z");  // includes the 2026-03-08 change
  int pieces = 0;
  while (t < end) {
    const double next = ny.NextBoundary(t);
    ASSERT_GT(next, t);
    ASSERT_EQ(ny.SlotAt(next - 0.5), ny.SlotAt(t));
    ASSERT_NE(ny.SlotAt(next), ny.SlotAt(t));
    t = next;
    ++pieces;
  }
  // The skipped local hour (02:00-03:00 on 03-08) removes no UTC hour: still 336 pieces.
  EXPECT_EQ(pieces, 14 * 24);
}

}  // namespace
}  // namespace cleanmap::maps

#include "planning/slot_pools.h"

#include <gtest/gtest.h>

#include "maps/weekly_hours.h"

namespace cleanmap::planning {
namespace {

// Hourly slots: Monday 00:00 is slot 0.
int Slot(int weekday, int hour) { return 24 * weekday + hour; }

TEST(PooledSlotMeanTest, AnObservedSlotAnswersForItself) {
  PooledSlotMean m(60);
  m.Add(Slot(0, 12), 3.0 * 2, 2);
  m.Add(Slot(1, 12), 1.0 * 2, 2);
  const auto e = m.At(Slot(0, 12));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->pool, SlotPool::kSlot);
  EXPECT_DOUBLE_EQ(e->value, 3.0);
  EXPECT_DOUBLE_EQ(e->weight, 2.0);
}

TEST(PooledSlotMeanTest, AnUnseenWeekdayTakesTheSameHourOfTheOtherWeekdays) {
  PooledSlotMean m(60);
  m.Add(Slot(0, 12), 4.0 * 1, 1);  // Monday lunch
  m.Add(Slot(1, 12), 2.0 * 3, 3);  // Tuesday lunch, watched longer
  m.Add(Slot(0, 9), 0.5, 1);       // Monday morning
  const auto friday = m.At(Slot(4, 12));
  ASSERT_TRUE(friday);
  EXPECT_EQ(friday->pool, SlotPool::kSameKindOfDay);
  EXPECT_DOUBLE_EQ(friday->value, (4.0 + 6.0) / 4.0);
  EXPECT_DOUBLE_EQ(friday->weight, 4.0);
  // Only weekdays were seen: Saturday lunch still takes lunch, from any day.
  const auto saturday = m.At(Slot(5, 12));
  ASSERT_TRUE(saturday);
  EXPECT_EQ(saturday->pool, SlotPool::kAnyDay);
  EXPECT_DOUBLE_EQ(saturday->value, 2.5);
  // An hour no day was seen at: the mean of everything.
  const auto night = m.At(Slot(2, 3));
  ASSERT_TRUE(night);
  EXPECT_EQ(night->pool, SlotPool::kAll);
  EXPECT_DOUBLE_EQ(night->value, (4.0 + 6.0 + 0.5) / 5.0);
}

TEST(PooledSlotMeanTest, WeekendsPoolWithWeekendsFirst) {
  PooledSlotMean m(60);
  m.Add(Slot(2, 15), 1.0, 1);  // Wednesday afternoon
  m.Add(Slot(5, 15), 6.0, 1);  // Saturday afternoon
  EXPECT_DOUBLE_EQ(m.At(Slot(6, 15))->value, 6.0);
  EXPECT_EQ(m.At(Slot(6, 15))->pool, SlotPool::kSameKindOfDay);
  EXPECT_DOUBLE_EQ(m.At(Slot(3, 15))->value, 1.0);
  // What an observed slot would get without its own samples.
  EXPECT_EQ(m.PooledAt(Slot(5, 15))->pool, SlotPool::kSameKindOfDay);
  EXPECT_DOUBLE_EQ(m.PooledAt(Slot(5, 15))->value, 6.0);
}

TEST(PooledSlotMeanTest, NothingAddedAnswersNothingAndBadInputIsIgnored) {
  PooledSlotMean m(30);
  EXPECT_EQ(m.slots_per_day(), 48);
  EXPECT_FALSE(m.At(10));
  m.Add(-1, 5.0, 1.0);
  m.Add(7 * 48, 5.0, 1.0);
  m.Add(3, 5.0, 0.0);
  EXPECT_FALSE(m.At(3));
  m.Add(3, 5.0, 1.0);
  EXPECT_DOUBLE_EQ(m.At(7 * 48 + 2)->value, 5.0);  // out of range: the overall mean
  EXPECT_EQ(m.At(48 + 3)->pool, SlotPool::kSameKindOfDay);
}

TEST(PooledSlotMeanTest, OpenAndClosedHoursPoolApart) {
  // A shop open 08-21, but only to 13 on Sunday.
  const auto open =
      maps::SlotsWithin(maps::ParseWeeklyHours({"mon-sat 08:00-21:00", "sun 09:00-13:00"}), 60);
  PooledSlotMean m(60, open);
  EXPECT_TRUE(m.Open(Slot(6, 10)));
  EXPECT_FALSE(m.Open(Slot(6, 15)));
  // Nobody is expected while closed before any closed hour was watched.
  const auto unseen = m.At(Slot(6, 15));
  ASSERT_TRUE(unseen);
  EXPECT_EQ(unseen->pool, SlotPool::kClosed);
  EXPECT_DOUBLE_EQ(unseen->value, 0.0);
  m.Add(Slot(0, 15), 8.0, 1);  // Monday afternoon, open
  m.Add(Slot(1, 15), 6.0, 1);  // Tuesday afternoon, open
  m.Add(Slot(2, 22), 0.5, 1);  // Wednesday night: the night shift restocks
  // Sunday afternoon is shut: not the weekday afternoons, but what the closed hours showed.
  EXPECT_EQ(m.At(Slot(6, 15))->pool, SlotPool::kClosed);
  EXPECT_DOUBLE_EQ(m.At(Slot(6, 15))->value, 0.5);
  EXPECT_DOUBLE_EQ(m.PooledAt(Slot(2, 22))->value, 0.5);
  EXPECT_EQ(m.At(Slot(2, 22))->pool, SlotPool::kSlot);
  // Saturday afternoon is open: the weekday afternoons, and no closed hour in the mean.
  EXPECT_EQ(m.At(Slot(5, 15))->pool, SlotPool::kAnyDay);
  EXPECT_DOUBLE_EQ(m.At(Slot(5, 15))->value, 7.0);
  EXPECT_DOUBLE_EQ(m.At(Slot(3, 3))->value, 0.5);  // Thursday 03:00: shut, like any night
  EXPECT_EQ(m.At(Slot(3, 10))->pool, SlotPool::kAll);
  EXPECT_DOUBLE_EQ(m.At(Slot(3, 10))->value, 7.0);
}

}  // namespace
}  // namespace cleanmap::planning

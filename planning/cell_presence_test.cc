#include "planning/cell_presence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "maps/weekly_hours.h"

namespace cleanmap::planning {
namespace {

constexpr int kSlotMinutes = 60;

// A cell of a shop floor: 0.25 people from 8:00 to 20:00 on weekdays, 0.15 at weekends, 0.02 at
// night.
double DaytimeOccupancy(int slot) {
  const int day = slot / 24, hour = slot % 24;
  if (hour < 8 || hour >= 20) return 0.02;
  return day < 5 ? 0.25 : 0.15;
}

// One mission's observation of the cell in `slot`: observed seconds and the person-seconds seen
// (occupancy with binomial-like noise of one look per 10 s).
std::pair<double, double> Observe(int slot, std::mt19937& rng) {
  std::uniform_real_distribution<double> seconds(120.0, 900.0);
  const double observed = seconds(rng);
  std::binomial_distribution<int> looks(static_cast<int>(observed / 10.0), DaytimeOccupancy(slot));
  return {10.0 * looks(rng), observed};
}

// Slot aggregates of cell 0 over the given (slot, person-seconds, observed) looks.
struct Aggregates {
  std::map<int, maps::TiledLayer> person_seconds, observed;
  void Add(int slot, double ps, double obs) {
    person_seconds[slot].At({0, 0}) += ps;
    observed[slot].At({0, 0}) += obs;
  }
  CellSpectrumTile Build() const {
    auto spectra = BuildCellSpectra(person_seconds, observed, kSlotMinutes, {});
    return spectra.at({0, 0});
  }
};

TEST(CellSpectrumTileTest, LearnsADailyRhythmAndPredictsHoursItNeverSaw) {
  std::mt19937 rng(7);
  Aggregates cell;
  // Three weeks, the robot at 4 random hours a day, never on Fridays.
  std::uniform_int_distribution<int> hour(0, 23);
  for (int week = 0; week < 3; ++week) {
    for (int day = 0; day < 7; ++day) {
      if (day == 4) continue;
      for (int k = 0; k < 4; ++k) {
        const int slot = day * 24 + hour(rng);
        const auto [ps, obs] = Observe(slot, rng);
        cell.Add(slot, ps, obs);
      }
    }
  }
  const CellSpectrumTile tile = cell.Build();
  ASSERT_TRUE(tile.Observed(0));
  EXPECT_FALSE(tile.Observed(1));
  EXPECT_FALSE(tile.Predict(1, 0.0).has_value());
  // Leaving each slot out, a rhythm predicts it better than the mean.
  EXPECT_GT(tile.BestOrder(0), 0);
  // Friday 13:00 and 03:00: never seen, but the rhythm of the other days says which is busy.
  const double friday_lunch = tile.Predict(0, SlotCentreOfWeek(4 * 24 + 13, kSlotMinutes)).value();
  const double friday_night = tile.Predict(0, SlotCentreOfWeek(4 * 24 + 3, kSlotMinutes)).value();
  EXPECT_GT(friday_lunch, 0.12);
  EXPECT_LT(friday_night, 0.06);
  double ps = 0, obs = 0;
  for (const auto& [slot, layer] : cell.observed) {
    obs += layer.Get({0, 0});
    ps += cell.person_seconds.at(slot).Get({0, 0});
  }
  EXPECT_NEAR(tile.Mean(0), ps / obs, 1e-4);
}

TEST(CellSpectrumTileTest, AConstantCellKeepsOrderZero) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> seconds(120.0, 900.0);
  Aggregates cell;
  for (int slot = 0; slot < 168; slot += 5) {
    const double obs = seconds(rng);
    cell.Add(slot, 0.1 * obs, obs);  // always 0.1 people, however long the look
  }
  const CellSpectrumTile tile = cell.Build();
  EXPECT_EQ(tile.BestOrder(0), 0);
  EXPECT_NEAR(*tile.Predict(0, 12345.0), 0.1, 1e-5);
}

TEST(CellSpectrumTileTest, ContributionsComeOutExactly) {
  CellSpectrumTile tile;
  maps::Tile ps{}, obs{};
  ps[5] = 30.0;
  obs[5] = 300.0;
  ps[1023] = 2.0;
  obs[1023] = 50.0;
  maps::Tile more_ps{}, more_obs{};
  more_ps[5] = 100.0;
  more_obs[5] = 200.0;
  tile.Add(SlotCentreOfWeek(10, kSlotMinutes), ps, obs);
  const double before = *tile.Predict(5, 1234.0, 2);
  tile.Add(SlotCentreOfWeek(40, kSlotMinutes), more_ps, more_obs);
  EXPECT_NEAR(tile.Mean(5), 130.0 / 500.0, 1e-6);
  for (size_t o = 0; o < geometry::kCellsPerTile; ++o) {
    more_ps[o] = -more_ps[o];
    more_obs[o] = -more_obs[o];
  }
  tile.Add(SlotCentreOfWeek(40, kSlotMinutes), more_ps, more_obs);
  EXPECT_NEAR(*tile.Predict(5, 1234.0, 2), before, 1e-5);
  EXPECT_NEAR(*tile.Predict(1023, 1234.0), 0.04, 1e-6);
  for (size_t o = 0; o < geometry::kCellsPerTile; ++o) {
    ps[o] = -ps[o];
    obs[o] = -obs[o];
  }
  tile.Add(SlotCentreOfWeek(10, kSlotMinutes), ps, obs);
  EXPECT_FALSE(tile.Observed(5));
  EXPECT_FALSE(tile.Observed(1023));
}

TEST(PooledCellHistogramTest, ClosedHoursPoolWithClosedHoursOnly) {
  // Open 08-20 on weekdays; slots are hourly from Monday 00:00.
  const auto open = maps::SlotsWithin(maps::ParseWeeklyHours({"mon-fri 08:00-20:00"}), 60);
  Aggregates cell;
  cell.Add(0 * 24 + 12, 900.0, 3600.0);  // Monday noon: a quarter of the time taken
  cell.Add(1 * 24 + 12, 900.0, 3600.0);
  const double prior = 3600.0;
  // Saturday noon is shut: never watched, and no closed hour was either, so nobody.
  const PooledCellHistogram saturday(cell.person_seconds, cell.observed, 5 * 24 + 12, 60, open);
  const auto unseen = saturday.At({0, 0}, 0, 0.25, prior);
  EXPECT_EQ(unseen.pool, SlotPool::kClosed);
  EXPECT_DOUBLE_EQ(unseen.value, 0.0);
  // Without opening hours it would take the weekday noons.
  const PooledCellHistogram blind(cell.person_seconds, cell.observed, 5 * 24 + 12, 60);
  EXPECT_EQ(blind.At({0, 0}, 0, 0.25, prior).pool, SlotPool::kAnyDay);
  EXPECT_NEAR(blind.At({0, 0}, 0, 0.25, prior).value, 0.25, 1e-9);
  // A night watched while shut: the closed level, drawn towards nobody by the prior.
  cell.Add(2 * 24 + 22, 360.0, 3600.0);
  const PooledCellHistogram again(cell.person_seconds, cell.observed, 5 * 24 + 12, 60, open);
  const auto closed = again.At({0, 0}, 0, 0.25, prior);
  EXPECT_EQ(closed.pool, SlotPool::kClosed);
  EXPECT_NEAR(closed.value, 360.0 / (3600.0 + prior), 1e-9);
  // An open slot never pools with the night.
  const PooledCellHistogram thursday(cell.person_seconds, cell.observed, 3 * 24 + 12, 60, open);
  EXPECT_EQ(thursday.At({0, 0}, 0, 0.25, prior).pool, SlotPool::kSameKindOfDay);
  EXPECT_NEAR(thursday.At({0, 0}, 0, 0.25, prior).value, 0.25, 1e-9);
}

TEST(CellSpectrumTileTest, ModelNamesParse) {
  EXPECT_EQ(maps::ParseCellPresenceModel("fremen"), maps::CellPresenceModel::kFremen);
  EXPECT_EQ(maps::ParseCellPresenceModel("best"), maps::CellPresenceModel::kBest);
  EXPECT_EQ(maps::ParseCellPresenceModel("histogram"), maps::CellPresenceModel::kHistogram);
  EXPECT_FALSE(maps::ParseCellPresenceModel("magic").has_value());
}

}  // namespace
}  // namespace cleanmap::planning

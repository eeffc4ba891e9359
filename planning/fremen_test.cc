#include "planning/fremen.h"

#include <gtest/gtest.h>

#include <iostream>
#include <random>

namespace cleanmap::planning {
namespace {

constexpr double kDay = 86400.0;
constexpr double kMonday = 1796598000.0;  // 2026-12-07 00:00 Europe/Rome

// People in a place: busy around 12:30 and 18:00, nobody at night, fewer on Sundays.
double Truth(double t) {
  const double day_s = std::fmod(t - kMonday, kDay);
  const int weekday = static_cast<int>(std::floor((t - kMonday) / kDay)) % 7;
  const double h = day_s / 3600.0;
  double p = 0.0;
  if (h > 7 && h < 21) {
    p = 1.0 + 3.0 * std::exp(-0.5 * std::pow((h - 12.5) / 1.2, 2)) +
        2.0 * std::exp(-0.5 * std::pow((h - 18.0) / 1.0, 2));
  }
  return weekday == 6 ? 0.4 * p : p;
}

std::vector<PresenceSample> Observe(int days, int per_day, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> hour(6.0, 22.0);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<PresenceSample> out;
  for (int d = 0; d < days; ++d) {
    for (int k = 0; k < per_day; ++k) {
      const double t = kMonday + d * kDay + hour(rng) * 3600.0;
      out.push_back({t, std::max(0.0, Truth(t) + noise(rng)), 1.0});
    }
  }
  return out;
}

TEST(FremenTest, FindsTheDailyRhythmFromIrregularSamples) {
  const auto train = Observe(21, 6, 1);
  const FremenModel model = FitFremen(train, {});
  ASSERT_GT(model.order(), 0);
  // The strongest component is the day (or a harmonic of it).
  const double period = model.components().front().period_s;
  EXPECT_NEAR(std::fmod(kDay, period), 0.0, 1.0) << period;
  const auto test = Observe(7, 24, 2);
  FremenModel flat = model;
  flat.SetOrder(0);
  const auto fremen = Evaluate([&](double t) { return model.Predict(t); }, test);
  const auto mean = Evaluate([&](double t) { return flat.Predict(t); }, test);
  std::cout << "FreMEn order " << model.order() << " RMSE " << fremen.rmse << ", static mean "
            << mean.rmse << "\n";
  EXPECT_LT(fremen.rmse, 0.75 * mean.rmse);
  // Lunch time beats the early morning (the night was never observed: no claim about it).
  EXPECT_GT(model.Predict(kMonday + 28 * kDay + 12.5 * 3600),
            model.Predict(kMonday + 28 * kDay + 8 * 3600) + 1.0);
}

// Four days of looks cannot show the week's rhythm: the fit keeps to a day and its fractions,
// which carry the lunch and evening peaks over to the days not seen.
TEST(FremenTest, LessThanAWeekOfSamplesUsesTheDailyHarmonicsOnly) {
  const FremenModel model = FitFremen(Observe(4, 40, 11), FremenConfig{});
  ASSERT_GT(model.order(), 0);
  for (const FremenComponent& c : model.components()) {
    const double per_day = kDay / c.period_s;
    EXPECT_NEAR(per_day, std::round(per_day), 1e-9) << c.period_s;
  }
  double friday = 0.0, mean = 0.0;
  for (double h = 8; h < 20; h += 0.5) {
    const double t = kMonday + 4 * kDay + h * 3600;
    friday += std::pow(model.Predict(t) - Truth(t), 2);
    mean += std::pow(model.mean() - Truth(t), 2);
  }
  EXPECT_LT(friday, 0.3 * mean);
  // A whole week of samples may use the week's harmonics again.
  const FremenModel week = FitFremen(Observe(14, 40, 12), FremenConfig{});
  bool any_weekly = false;
  for (const FremenComponent& c : week.components()) {
    const double per_day = kDay / c.period_s;
    any_weekly |= std::abs(per_day - std::round(per_day)) > 1e-6;
  }
  EXPECT_TRUE(any_weekly);  // Sunday is quieter: a weekly component
}

TEST(FremenTest, IncrementalEqualsBatchAndNeverNegative) {
  const auto samples = Observe(7, 4, 3);
  FremenModel one_by_one, batch;
  for (const auto& s : samples) one_by_one.Add(s);
  batch.Add(samples);
  one_by_one.SetOrder(3);
  batch.SetOrder(3);
  for (double t = kMonday; t < kMonday + 7 * kDay; t += 3600) {
    EXPECT_NEAR(one_by_one.Predict(t), batch.Predict(t), 1e-9);
    EXPECT_GE(batch.Predict(t), 0.0);
  }
  EXPECT_EQ(batch.sample_count(), samples.size());
  // Samples without weight or with a non-finite value are ignored.
  batch.Add({kMonday, std::nan(""), 1.0});
  batch.Add({kMonday, 5.0, 0.0});
  EXPECT_EQ(batch.sample_count(), samples.size());
}

TEST(FremenTest, AConstantSampledAtFixedHoursHasNoRhythm) {
  // A robot that always comes at 9:00 and 15:00 sees a constant 2 people: the sampling pattern
  // alone must not create components.
  std::vector<PresenceSample> samples;
  for (int d = 0; d < 14; ++d) {
    for (double h : {9.0, 15.0}) samples.push_back({kMonday + d * kDay + h * 3600, 2.0, 1.0});
  }
  FremenModel model;
  model.Add(samples);
  model.SetOrder(4);
  for (double t = kMonday; t < kMonday + 2 * kDay; t += 1800)
    EXPECT_NEAR(model.Predict(t), 2.0, 1e-6);
}

}  // namespace
}  // namespace cleanmap::planning

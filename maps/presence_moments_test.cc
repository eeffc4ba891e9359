#include "maps/presence_moments.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "common/errors.h"

namespace cleanmap::maps {
namespace {

constexpr double kMonday = 1796598000;  // 2026-12-07 00:00 Europe/Rome

std::vector<ZonePresenceSample> Samples(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> when(0, 21 * 86400.0), value(0, 5), weight(10, 600);
  std::vector<ZonePresenceSample> out;
  for (int k = 0; k < n; ++k) {
    const double t = kMonday + when(rng);
    out.push_back({t, static_cast<int>((t - kMonday) / 3600) % 168, value(rng), weight(rng)});
  }
  return out;
}

TEST(PresenceMomentsTest, GramIsTheWeightedSumOfFeatureProductsOfOpenSamples) {
  std::mt19937 rng(3);
  const auto samples = Samples(50, rng);
  PresenceMoments m(168);
  for (size_t k = 0; k < samples.size(); ++k) m.Add(samples[k], k % 5 != 0);
  double x[PresenceMoments::kFeatures];
  for (int f = 0; f < PresenceMoments::kFolds; ++f) {
    double g_3_17 = 0, rhs_9 = 0, yy = 0, n = 0, slot_w = 0;
    for (size_t k = 0; k < samples.size(); ++k) {
      const ZonePresenceSample& s = samples[k];
      if (PresenceMoments::FoldOf(s.t) != f) continue;
      if (s.slot == samples[0].slot) slot_w += s.weight;
      if (k % 5 == 0) continue;
      PresenceMoments::Features(s.t, x);
      g_3_17 += s.weight * x[3] * x[17];
      rhs_9 += s.weight * s.value * x[9];
      yy += s.weight * s.value * s.value;
      ++n;
    }
    const PresenceMoments::Fold& fold = m.fold(f);
    EXPECT_NEAR(fold.gram[PresenceMoments::GramIndex(3, 17)], g_3_17, 1e-9);
    EXPECT_NEAR(fold.rhs[9], rhs_9, 1e-9);
    EXPECT_NEAR(fold.open_yy, yy, 1e-9);
    EXPECT_EQ(fold.open_samples, n);
    EXPECT_NEAR(fold.slot_w[static_cast<size_t>(samples[0].slot)], slot_w, 1e-9);
  }
}

TEST(PresenceMomentsTest, TakingSamplesOutLeavesTheSumsOfTheOthers) {
  std::mt19937 rng(5);
  const auto kept = Samples(30, rng), replaced = Samples(10, rng);
  PresenceMoments only_kept(168), both(168);
  for (const auto& s : kept) {
    only_kept.Add(s, true);
    both.Add(s, true);
  }
  for (const auto& s : replaced) both.Add(s, true);
  for (const auto& s : replaced) both.Add(s, true, -1.0);
  for (int f = 0; f < PresenceMoments::kFolds; ++f) {
    for (size_t i = 0; i < both.fold(f).gram.size(); ++i) {
      ASSERT_NEAR(both.fold(f).gram[i], only_kept.fold(f).gram[i], 1e-9) << i;
    }
    EXPECT_NEAR(both.fold(f).open_samples, only_kept.fold(f).open_samples, 1e-12);
  }
}

TEST(PresenceMomentsTest, ConsecutiveDaysFallInDifferentFolds) {
  std::vector<int> folds;
  for (int d = 0; d < PresenceMoments::kFolds; ++d) {
    folds.push_back(PresenceMoments::FoldOf(kMonday + d * 86400.0 + 12 * 3600));
  }
  std::sort(folds.begin(), folds.end());
  EXPECT_EQ(folds, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(PresenceMoments::FoldOf(kMonday + 3600), PresenceMoments::FoldOf(kMonday + 7200));
}

TEST(PresenceMomentsTest, EncodedMomentsDecodeToTheSameAndGarbageIsRefused) {
  std::mt19937 rng(7);
  PresenceMoments m(168);
  for (const auto& s : Samples(20, rng)) m.Add(s, true);
  const std::string data = m.Encode();
  const PresenceMoments back = PresenceMoments::Decode(data);
  EXPECT_EQ(back.slot_count(), 168);
  for (int f = 0; f < PresenceMoments::kFolds; ++f) {
    EXPECT_EQ(back.fold(f).gram, m.fold(f).gram);
    EXPECT_EQ(back.fold(f).slot_wyy, m.fold(f).slot_wyy);
    EXPECT_EQ(back.fold(f).open_yy, m.fold(f).open_yy);
  }
  EXPECT_THROW(PresenceMoments::Decode(data.substr(0, data.size() - 8)), InvalidInput);
  EXPECT_THROW(PresenceMoments::Decode("PM2"), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::maps

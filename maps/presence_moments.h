// The sums a zone's presence models are fitted from, so that fitting them never reads the
// samples again (planning/planner.h).
//
// A zone's samples are its expected people per mission and slot (zone_presence.h), at the middle
// of the mission's time in the slot, weighted by the observed seconds per zone cell. The models
// are a weighted least-squares fit over harmonics of the week (FreMEn, planning/fremen.h), the
// slot histogram and the static mean; all three are fitted from sums that are additive in the
// samples: per slot, the weight, weighted value and weighted squared value; over the harmonic
// features x(t) = [1, cos w1 t, sin w1 t, ..., cos wK t, sin wK t], the weighted Gram matrix
// sum w x x' and right-hand side sum w y x of the samples in open slots (FreMEn learns the open
// hours only). A mission's samples are added when it ends and taken out when it is replaced, so
// the sums cost the same after 3 missions as after 3,000.
//
// The sums are kept apart in kFolds folds by UTC day (day number mod kFolds): a model fitted on
// the other folds is scored on each, which is how planning chooses a zone's model and FreMEn's
// order without holding samples back. Consecutive days fall in different folds, and a fold
// covers every weekday after kFolds weeks.
#pragma once

#include <array>
#include <complex>
#include <string>
#include <string_view>
#include <vector>

namespace cleanmap::maps {

// e^{-i 2 pi k t / period}, with t reduced modulo the period first so that the phase stays
// exact for Unix times (k t / P would lose digits at t ~ 1.8e9 s).
std::complex<double> HarmonicRotor(double t, double period_s, int k);

struct ZonePresenceSample {
  double t = 0.0;       // UTC seconds
  int slot = 0;         // of the site's week
  double value = 0.0;   // expected people in the zone
  double weight = 0.0;  // observed seconds per zone cell
};

class PresenceMoments {
 public:
  static constexpr int kFolds = 4;
  static constexpr int kHarmonics = 42;  // of the week: down to 4 h
  static constexpr int kFeatures = 1 + 2 * kHarmonics;
  static constexpr double kWeekSeconds = 7 * 86400.0;

  struct Fold {
    // Over the samples in open slots: the upper triangle of sum w x x', row by row
    // (kFeatures (kFeatures + 1) / 2 values), sum w y x, sum w y^2 and their count.
    std::vector<double> gram, rhs;
    double open_yy = 0.0;
    double open_samples = 0.0;
    std::array<double, 7> open_weekday_w{};  // by UTC day of the week, Monday first
    // Over all samples, per slot: sum w, sum w y, sum w y^2 and the count.
    std::vector<double> slot_w, slot_wy, slot_wyy, slot_samples;
  };

  explicit PresenceMoments(int slot_count = 0);

  // Adds `sign` times the sample (-1 takes out one added before). `open`: the sample's slot is
  // within the site's opening hours. Samples of slots outside [0, slot_count) are ignored.
  void Add(const ZonePresenceSample& sample, bool open, double sign = 1.0);

  int slot_count() const { return slot_count_; }
  // No samples left (rounding aside): every one added was taken out again.
  bool Empty() const;
  const Fold& fold(int f) const { return folds_[static_cast<size_t>(f)]; }
  static int FoldOf(double t);
  // x(t) as above, into kFeatures values.
  static void Features(double t, double* x);
  // Index of (row, col) with row <= col in Fold::gram.
  static size_t GramIndex(int row, int col);

  // A binary form for the store; Decode throws InvalidInput if `data` is not one.
  std::string Encode() const;
  static PresenceMoments Decode(std::string_view data);

 private:
  int slot_count_;
  std::array<Fold, kFolds> folds_;
};

}  // namespace cleanmap::maps

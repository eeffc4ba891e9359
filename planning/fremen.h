// FreMEn (Frequency Map Enhancement; Krajnik et al., "FreMEn: Frequency Map Enhancement for
// Long-Term Mobile Robot Autonomy in Changing Environments", T-RO 2017): a state observed at
// irregular times is modelled as its mean plus the few periodic components with the largest
// amplitudes, from candidate periods base/1, base/2, ..., base/N (a week down to 4 hours by
// default). The spectrum is kept as running sums, so samples are added one at a time and the
// model never needs the history; irregular sampling is corrected for (the sampling pattern's own
// spectrum is subtracted), which matters for a robot that only looks at certain hours.
#pragma once

#include <cmath>
#include <complex>
#include <span>
#include <vector>

namespace cleanmap::planning {

struct PresenceSample {
  double t = 0.0;       // UTC seconds (the middle of the observed interval)
  double value = 0.0;   // e.g. expected people in a zone
  double weight = 1.0;  // e.g. observed seconds behind the value
};

struct FremenConfig {
  double base_period_s = 7 * 86400.0;
  // Candidate periods base/1 .. base/harmonics: a week down to 4 hours. Shorter periods alias
  // with a robot that comes at regular hours (every 2 h looks the same as 1.2 h rhythms).
  int harmonics = 42;
  int max_order = 6;  // at most this many components are used
  // Only every harmonic_step-th harmonic is a candidate. With a week as base, 7 leaves a day and
  // its fractions: what FitFremen uses when the samples do not reach every day of the week, as
  // the week's longer rhythms cannot be seen then and only extrapolate into the unseen days.
  int harmonic_step = 1;
};

struct FremenComponent {
  double period_s = 0.0;
  double amplitude = 0.0;  // of the cosine
  double phase = 0.0;      // radians: value(t) includes amplitude * cos(omega t + phase)
};

// e^{-i 2 pi k t / period}: the rotor the running sums use for harmonic k.
std::complex<double> FremenRotor(double t, double period_s, int k);

// The `order` strongest components of running sums over harmonics 1..value_spectrum.size() of
// base_period_s, with the sampling pattern's leakage of the mean removed.
std::vector<FremenComponent> StrongestComponents(
    double base_period_s, double weight, double mean,
    std::span<const std::complex<double>> value_spectrum,
    std::span<const std::complex<double>> sampling_spectrum, int order, int harmonic_step = 1);

// mean + sum of the components at t, never negative.
double PredictComponents(double base_period_s, double mean,
                         std::span<const FremenComponent> components, double t);

class FremenModel {
 public:
  explicit FremenModel(FremenConfig config = {});

  void Add(const PresenceSample& sample);
  void Add(const std::vector<PresenceSample>& samples);
  // How many components Predict uses (clamped to [0, max_order]); 0 is the static mean. The
  // components are the strongest of the running spectrum.
  void SetOrder(int order);
  // Refines the model on its samples (the running sums cannot do this): components chosen one at
  // a time as the strongest period of what the previous ones left unexplained, and the mean and
  // all amplitudes refitted by weighted least squares after each choice. With a robot that only
  // sees certain hours, the plain spectrum's components leak into each other; this does not.
  void FitLeastSquares(const std::vector<PresenceSample>& samples, int order);
  int order() const { return order_; }

  double Predict(double t) const;  // never negative
  double mean() const { return mean_; }
  double total_weight() const { return weight_; }
  size_t sample_count() const { return samples_; }
  // The components in use, strongest first.
  const std::vector<FremenComponent>& components() const { return components_; }

 private:
  void Refresh();

  FremenConfig config_;
  double weight_ = 0.0, weighted_sum_ = 0.0;
  size_t samples_ = 0;
  std::vector<std::complex<double>> value_spectrum_;     // sum w s e^{-i w_k t}
  std::vector<std::complex<double>> sampling_spectrum_;  // sum w e^{-i w_k t}
  int order_ = 0;
  double mean_ = 0.0;
  std::vector<FremenComponent> components_;
};

// Weighted mean absolute and root-mean-square error of a predictor over samples.
struct PredictionError {
  double mae = 0.0, rmse = 0.0;
  size_t samples = 0;
};
template <typename Predictor>
PredictionError Evaluate(const Predictor& predict, const std::vector<PresenceSample>& samples) {
  PredictionError e;
  double w = 0.0;
  for (const PresenceSample& s : samples) {
    const double d = predict(s.t) - s.value;
    e.mae += s.weight * (d < 0 ? -d : d);
    e.rmse += s.weight * d * d;
    w += s.weight;
  }
  e.samples = samples.size();
  if (w > 0) {
    e.mae /= w;
    e.rmse = std::sqrt(e.rmse / w);
  }
  return e;
}

// Fits on the earlier part of the samples (by time), picks the order with the smallest RMSE on
// the later `holdout_fraction`, then refits on all samples with that order. Samples spanning less
// than the base period minus a day use the daily harmonics only (harmonic_step).
FremenModel FitFremen(std::vector<PresenceSample> samples, FremenConfig config,
                      double holdout_fraction = 0.25);

}  // namespace cleanmap::planning

// FreMEn (Frequency Map Enhancement; Krajnik et al., "FreMEn: Frequency Map Enhancement for
// Long-Term Mobile Robot Autonomy in Changing Environments", T-RO 2017): a state observed at
// irregular times is modelled as its mean plus the few periodic components with the largest
// amplitudes, from candidate periods base/1, base/2, ..., base/N (a week down to 4 hours by
// default). The spectrum is kept as running sums, so samples are added one at a time and the
// model never needs the history; irregular sampling is corrected for (the sampling pattern's own
// spectrum is subtracted), which matters for a robot that only looks at certain hours.
#pragma once

#include <Eigen/Core>
#include <array>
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
  // all amplitudes refitted by weighted least squares after each choice (FitPath). With a robot
  // that only sees certain hours, the plain spectrum's components leak into each other; this
  // does not.
  void FitLeastSquares(const std::vector<PresenceSample>& samples, int order);
  // Sets the fitted mean and components (strongest first) a least-squares fit found.
  void SetFit(double mean, std::vector<FremenComponent> components);
  int order() const { return order_; }

  double Predict(double t) const;  // never negative
  double mean() const { return mean_; }
  double base_period_s() const { return config_.base_period_s; }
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

// The weighted least-squares sums of samples over the features x(t) = [1, cos w1 t, sin w1 t,
// ..., cos wH t, sin wH t] of harmonics 1..H of the base period: sum w x x', sum w y x, sum w y^2
// and the count, and the weight per day of the week (UTC; the harmonics the samples can
// support depend on it). Additive: what a model is fitted and scored from without its samples.
struct FremenNormalEquations {
  explicit FremenNormalEquations(int harmonics = 0);
  void Add(const PresenceSample& s, double base_period_s);
  FremenNormalEquations& operator+=(const FremenNormalEquations& other);
  FremenNormalEquations& operator-=(const FremenNormalEquations& other);
  int harmonics() const { return static_cast<int>(rhs.size() / 2); }
  double weight() const { return gram.size() > 0 ? gram(0, 0) : 0.0; }

  Eigen::MatrixXd gram;
  Eigen::VectorXd rhs;
  double yy = 0.0, samples = 0.0;
  std::array<double, 7> weekday_weight{};  // Monday first
};

// The greedy least-squares fits of orders 0..config.max_order from the sums: each order adds the
// harmonic (every harmonic_step-th) most correlated with what the previous fit left, then
// refits the mean and every amplitude (a little ridge keeps hours never seen from swinging).
// Orders the data cannot add to repeat the last fit.
std::vector<FremenModel> FitPath(const FremenNormalEquations& sums, const FremenConfig& config);
// sum w (model(t) - y)^2 over the samples behind `sums` (not clamped at 0 as Predict is).
double SquaredError(const FremenModel& model, const FremenNormalEquations& sums);
// `config` with the daily harmonics only (harmonic_step 7) when the base period is a week and
// the samples miss a day of the week: the week's longer rhythms cannot be seen then and would
// only extrapolate into the unseen days.
FremenConfig SupportedConfig(FremenConfig config, const FremenNormalEquations& sums);

// Cross-validation over folds of samples: every order's path fitted on the other folds predicts
// each fold; `order` has the least summed squared error (the lower on a tie). Folds without
// samples, or with none in the others, are not scored; `scored_weight` is the weight scored.
struct FremenCrossValidation {
  int order = 0;
  std::vector<double> squared_error;  // per order, summed over the scored folds
  double scored_weight = 0.0, scored_samples = 0.0;
  std::vector<bool> scored;  // per fold
};
FremenCrossValidation CrossValidateOrder(std::span<const FremenNormalEquations> folds,
                                         const FremenConfig& config);

// FreMEn fitted to samples: their sums kept by day in maps::PresenceMoments's folds, the order
// chosen by CrossValidateOrder, the path fitted on all of them (SupportedConfig) at that order.
// The same fit planning makes from a zone's stored moments.
FremenModel FitFremen(const std::vector<PresenceSample>& samples, FremenConfig config);

}  // namespace cleanmap::planning

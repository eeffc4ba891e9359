#include "mapstore/fremen.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cleanmap::mapstore {
namespace {

// e^{-i 2 pi k t / P}, with t reduced modulo P first so that the phase stays exact for Unix
// times (k t / P would lose digits at t ~ 1.8e9 s).
std::complex<double> Rotor(double t, double period, int k) {
  const double cycle = std::fmod(std::fmod(t, period) + period, period) / period;
  const double angle = 2.0 * M_PI * std::fmod(cycle * k, 1.0);
  return {std::cos(angle), -std::sin(angle)};
}

}  // namespace

FremenModel::FremenModel(FremenConfig config)
    : config_(config),
      value_spectrum_(static_cast<size_t>(std::max(0, config.harmonics))),
      sampling_spectrum_(static_cast<size_t>(std::max(0, config.harmonics))) {}

void FremenModel::Add(const PresenceSample& s) {
  if (!(s.weight > 0) || !std::isfinite(s.value) || !std::isfinite(s.t)) return;
  weight_ += s.weight;
  weighted_sum_ += s.weight * s.value;
  ++samples_;
  for (int k = 1; k <= config_.harmonics; ++k) {
    const std::complex<double> r = Rotor(s.t, config_.base_period_s, k);
    value_spectrum_[static_cast<size_t>(k - 1)] += s.weight * s.value * r;
    sampling_spectrum_[static_cast<size_t>(k - 1)] += s.weight * r;
  }
  Refresh();
}

void FremenModel::Add(const std::vector<PresenceSample>& samples) {
  const int order = order_;
  order_ = 0;  // one refresh at the end, not per sample
  for (const auto& s : samples) Add(s);
  order_ = order;
  Refresh();
}

void FremenModel::SetOrder(int order) {
  order_ = std::clamp(order, 0, config_.max_order);
  Refresh();
}

double FremenModel::mean() const { return weight_ > 0 ? weighted_sum_ / weight_ : 0.0; }

void FremenModel::Refresh() {
  components_.clear();
  if (order_ == 0 || weight_ <= 0) return;
  const double m = mean();
  std::vector<std::pair<double, FremenComponent>> all;
  for (int k = 1; k <= config_.harmonics; ++k) {
    // The mean's own leakage through the sampling pattern is removed: a robot that only comes at
    // 9:00 sees a "daily rhythm" in any constant.
    const std::complex<double> gamma = (value_spectrum_[static_cast<size_t>(k - 1)] -
                                        m * sampling_spectrum_[static_cast<size_t>(k - 1)]) /
                                       weight_;
    const double amplitude = 2.0 * std::abs(gamma);
    all.push_back({amplitude, {config_.base_period_s / k, amplitude, std::arg(gamma)}});
  }
  const size_t n = std::min(all.size(), static_cast<size_t>(order_));
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n), all.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  for (size_t i = 0; i < n; ++i) components_.push_back(all[i].second);
}

double FremenModel::Predict(double t) const {
  double p = mean();
  for (const FremenComponent& c : components_) {
    // gamma e^{+i w t}: the conjugate rotor of the one the sums used.
    const int k = static_cast<int>(std::lround(config_.base_period_s / c.period_s));
    const std::complex<double> r = std::conj(Rotor(t, config_.base_period_s, k));
    p += c.amplitude * std::real(std::polar(1.0, c.phase) * r);
  }
  return std::max(0.0, p);
}

FremenModel FitFremen(std::vector<PresenceSample> samples, const FremenConfig& config,
                      double holdout_fraction) {
  std::sort(samples.begin(), samples.end(),
            [](const PresenceSample& a, const PresenceSample& b) { return a.t < b.t; });
  const auto split = static_cast<std::ptrdiff_t>(
      std::floor(static_cast<double>(samples.size()) * (1.0 - holdout_fraction)));
  int best_order = 0;
  if (split > 0 && split < static_cast<std::ptrdiff_t>(samples.size())) {
    FremenModel train(config);
    train.Add(std::vector<PresenceSample>(samples.begin(), samples.begin() + split));
    const std::vector<PresenceSample> test(samples.begin() + split, samples.end());
    double best = std::numeric_limits<double>::infinity();
    for (int order = 0; order <= config.max_order; ++order) {
      train.SetOrder(order);
      const double rmse = Evaluate([&](double t) { return train.Predict(t); }, test).rmse;
      if (rmse < best - 1e-12) {
        best = rmse;
        best_order = order;
      }
    }
  }
  FremenModel model(config);
  model.Add(samples);
  model.SetOrder(best_order);
  return model;
}

}  // namespace cleanmap::mapstore

#include "planning/fremen.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace cleanmap::planning {

// t is reduced modulo the period first so that the phase stays exact for Unix times (k t / P
// would lose digits at t ~ 1.8e9 s).
std::complex<double> FremenRotor(double t, double period, int k) {
  const double cycle = std::fmod(std::fmod(t, period) + period, period) / period;
  const double angle = 2.0 * M_PI * std::fmod(cycle * k, 1.0);
  return {std::cos(angle), -std::sin(angle)};
}

std::vector<FremenComponent> StrongestComponents(
    double base_period_s, double weight, double mean,
    std::span<const std::complex<double>> value_spectrum,
    std::span<const std::complex<double>> sampling_spectrum, int order, int harmonic_step) {
  std::vector<FremenComponent> out;
  if (order <= 0 || !(weight > 0)) return out;
  // Ranked by squared amplitude; amplitude and phase only for the chosen (a heatmap ranks the
  // harmonics of every cell).
  std::vector<std::pair<double, size_t>> all;
  std::vector<std::complex<double>> gammas(value_spectrum.size());
  const auto step = static_cast<size_t>(std::max(1, harmonic_step));
  for (size_t k = step; k <= value_spectrum.size(); k += step) {
    // The mean's own leakage through the sampling pattern is removed: a robot that only comes at
    // 9:00 sees a "daily rhythm" in any constant.
    gammas[k - 1] = (value_spectrum[k - 1] - mean * sampling_spectrum[k - 1]) / weight;
    all.push_back({std::norm(gammas[k - 1]), k});
  }
  const size_t n = std::min(all.size(), static_cast<size_t>(order));
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n), all.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  for (size_t i = 0; i < n; ++i) {
    const size_t k = all[i].second;
    out.push_back({base_period_s / static_cast<double>(k), 2.0 * std::abs(gammas[k - 1]),
                   std::arg(gammas[k - 1])});
  }
  return out;
}

double PredictComponents(double base_period_s, double mean,
                         std::span<const FremenComponent> components, double t) {
  double p = mean;
  for (const FremenComponent& c : components) {
    // gamma e^{+i w t}: the conjugate rotor of the one the sums used.
    const int k = static_cast<int>(std::lround(base_period_s / c.period_s));
    const std::complex<double> r = std::conj(FremenRotor(t, base_period_s, k));
    p += c.amplitude * std::real(std::polar(1.0, c.phase) * r);
  }
  return std::max(0.0, p);
}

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
    const std::complex<double> r = FremenRotor(s.t, config_.base_period_s, k);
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

void FremenModel::Refresh() {
  mean_ = weight_ > 0 ? weighted_sum_ / weight_ : 0.0;
  components_ = StrongestComponents(config_.base_period_s, weight_, mean_, value_spectrum_,
                                    sampling_spectrum_, order_, config_.harmonic_step);
}

void FremenModel::FitLeastSquares(const std::vector<PresenceSample>& samples, int order) {
  order = std::clamp(order, 0, config_.max_order);
  std::vector<PresenceSample> used;
  for (const auto& s : samples) {
    if (s.weight > 0 && std::isfinite(s.value) && std::isfinite(s.t)) used.push_back(s);
  }
  order_ = order;
  Refresh();  // the spectral answer, kept if there is too little data for more
  if (used.empty()) return;
  const auto n = static_cast<Eigen::Index>(used.size());
  Eigen::VectorXd y(n), w(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    y(i) = used[static_cast<size_t>(i)].value;
    w(i) = used[static_cast<size_t>(i)].weight;
  }
  std::vector<int> chosen;  // harmonics k
  Eigen::VectorXd beta = Eigen::VectorXd::Constant(1, y.dot(w) / w.sum());
  auto design = [&](const std::vector<int>& ks) {
    Eigen::MatrixXd x(n, 1 + 2 * static_cast<Eigen::Index>(ks.size()));
    for (Eigen::Index i = 0; i < n; ++i) {
      x(i, 0) = 1.0;
      for (size_t c = 0; c < ks.size(); ++c) {
        const std::complex<double> r =
            FremenRotor(used[static_cast<size_t>(i)].t, config_.base_period_s, ks[c]);
        x(i, 1 + 2 * static_cast<Eigen::Index>(c)) = r.real();   // cos
        x(i, 2 + 2 * static_cast<Eigen::Index>(c)) = -r.imag();  // sin
      }
    }
    return x;
  };
  const int stride = std::max(1, config_.harmonic_step);
  for (int step = 0; step < order; ++step) {
    const Eigen::VectorXd residual = y - design(chosen) * beta;
    int best_k = 0;
    double best = 0.0;
    for (int k = stride; k <= config_.harmonics; k += stride) {
      if (std::find(chosen.begin(), chosen.end(), k) != chosen.end()) continue;
      std::complex<double> sum = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        sum += w(i) * residual(i) *
               FremenRotor(used[static_cast<size_t>(i)].t, config_.base_period_s, k);
      }
      if (std::abs(sum) > best) {
        best = std::abs(sum);
        best_k = k;
      }
    }
    if (best_k == 0) break;
    chosen.push_back(best_k);
    const Eigen::MatrixXd x = design(chosen);
    // A little ridge keeps hours the robot never saw from swinging wildly.
    Eigen::MatrixXd normal = x.transpose() * w.asDiagonal() * x;
    const double ridge = 1e-3 * w.sum();
    for (Eigen::Index d = 1; d < normal.rows(); ++d) normal(d, d) += ridge;
    beta = normal.ldlt().solve(x.transpose() * (w.asDiagonal() * y));
  }
  mean_ = beta(0);
  components_.clear();
  for (size_t c = 0; c < chosen.size(); ++c) {
    const double a = beta(1 + 2 * static_cast<Eigen::Index>(c));
    const double b = beta(2 + 2 * static_cast<Eigen::Index>(c));
    // a cos(wt) + b sin(wt) = A cos(wt + phase) with A = |(a, b)|, phase = atan2(-b, a).
    components_.push_back({config_.base_period_s / chosen[c], std::hypot(a, b), std::atan2(-b, a)});
  }
}

double FremenModel::Predict(double t) const {
  return PredictComponents(config_.base_period_s, mean_, components_, t);
}

FremenModel FitFremen(std::vector<PresenceSample> samples, FremenConfig config,
                      double holdout_fraction) {
  std::sort(samples.begin(), samples.end(),
            [](const PresenceSample& a, const PresenceSample& b) { return a.t < b.t; });
  constexpr double kDay = 86400.0;
  const double days_per_base = std::round(config.base_period_s / kDay);
  if (!samples.empty() && days_per_base > 1 &&
      samples.back().t - samples.front().t < config.base_period_s - kDay) {
    config.harmonic_step = static_cast<int>(days_per_base);
  }
  const auto split = static_cast<std::ptrdiff_t>(
      std::floor(static_cast<double>(samples.size()) * (1.0 - holdout_fraction)));
  int best_order = 0;
  if (split > 0 && split < static_cast<std::ptrdiff_t>(samples.size())) {
    const std::vector<PresenceSample> fit(samples.begin(), samples.begin() + split);
    FremenModel train(config);
    train.Add(fit);
    const std::vector<PresenceSample> test(samples.begin() + split, samples.end());
    double best = std::numeric_limits<double>::infinity();
    for (int order = 0; order <= config.max_order; ++order) {
      train.FitLeastSquares(fit, order);
      const double rmse = Evaluate([&](double t) { return train.Predict(t); }, test).rmse;
      if (rmse < best - 1e-12) {
        best = rmse;
        best_order = order;
      }
    }
  }
  FremenModel model(config);
  model.Add(samples);
  model.FitLeastSquares(samples, best_order);
  return model;
}

}  // namespace cleanmap::planning

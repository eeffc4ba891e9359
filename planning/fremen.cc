#include "planning/fremen.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "maps/presence_moments.h"

namespace cleanmap::planning {

std::complex<double> FremenRotor(double t, double period, int k) {
  return maps::HarmonicRotor(t, period, k);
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
  order_ = std::clamp(order, 0, config_.max_order);
  FremenNormalEquations sums(config_.harmonics);
  for (const PresenceSample& s : samples) sums.Add(s, config_.base_period_s);
  Refresh();  // the spectral answer, kept if there is no data
  if (!(sums.weight() > 0)) return;
  const FremenModel fit = FitPath(sums, config_)[static_cast<size_t>(order_)];
  SetFit(fit.mean_, fit.components_);
}

void FremenModel::SetFit(double mean, std::vector<FremenComponent> components) {
  mean_ = mean;
  components_ = std::move(components);
  order_ = static_cast<int>(components_.size());
}

double FremenModel::Predict(double t) const {
  return PredictComponents(config_.base_period_s, mean_, components_, t);
}

FremenNormalEquations::FremenNormalEquations(int harmonics)
    : gram(Eigen::MatrixXd::Zero(1 + 2 * harmonics, 1 + 2 * harmonics)),
      rhs(Eigen::VectorXd::Zero(2 * harmonics + 1)) {}

void FremenNormalEquations::Add(const PresenceSample& s, double base_period_s) {
  if (!(s.weight > 0) || !std::isfinite(s.value) || !std::isfinite(s.t)) return;
  Eigen::VectorXd x(rhs.size());
  x(0) = 1.0;
  for (int k = 1; k <= harmonics(); ++k) {
    const std::complex<double> r = FremenRotor(s.t, base_period_s, k);
    x(2 * k - 1) = r.real();
    x(2 * k) = -r.imag();
  }
  gram.selfadjointView<Eigen::Upper>().rankUpdate(x, s.weight);
  gram.triangularView<Eigen::StrictlyLower>() = gram.transpose();
  rhs += s.weight * s.value * x;
  yy += s.weight * s.value * s.value;
  ++samples;
  // 1970-01-01 was a Thursday.
  const auto day = static_cast<int64_t>(std::floor(s.t / 86400.0));
  weekday_weight[static_cast<size_t>(((day + 3) % 7 + 7) % 7)] += s.weight;
}

FremenNormalEquations& FremenNormalEquations::operator+=(const FremenNormalEquations& other) {
  gram += other.gram;
  rhs += other.rhs;
  yy += other.yy;
  samples += other.samples;
  for (size_t d = 0; d < 7; ++d) weekday_weight[d] += other.weekday_weight[d];
  return *this;
}

FremenNormalEquations& FremenNormalEquations::operator-=(const FremenNormalEquations& other) {
  gram -= other.gram;
  rhs -= other.rhs;
  yy -= other.yy;
  samples -= other.samples;
  for (size_t d = 0; d < 7; ++d) weekday_weight[d] -= other.weekday_weight[d];
  return *this;
}

namespace {

// The model of a fit: beta over [1, cos, sin of each chosen harmonic].
FremenModel ModelOf(const FremenConfig& config, const std::vector<int>& chosen,
                    const Eigen::VectorXd& beta) {
  std::vector<FremenComponent> components;
  for (size_t c = 0; c < chosen.size(); ++c) {
    const double a = beta(1 + 2 * static_cast<Eigen::Index>(c));
    const double b = beta(2 + 2 * static_cast<Eigen::Index>(c));
    // a cos(wt) + b sin(wt) = A cos(wt + phase) with A = |(a, b)|, phase = atan2(-b, a).
    components.push_back({config.base_period_s / chosen[c], std::hypot(a, b), std::atan2(-b, a)});
  }
  FremenModel model(config);
  model.SetFit(beta(0), std::move(components));
  return model;
}

// The feature indices of [1, cos k, sin k for k in chosen].
std::vector<Eigen::Index> FeaturesOf(const std::vector<int>& chosen) {
  std::vector<Eigen::Index> idx{0};
  for (const int k : chosen) {
    idx.push_back(2 * k - 1);
    idx.push_back(2 * k);
  }
  return idx;
}

// The candidate harmonic most correlated with the residual of beta over idx; 0 if none is.
int StrongestResidualHarmonic(const FremenNormalEquations& sums, const FremenConfig& config,
                              const std::vector<int>& chosen, const std::vector<Eigen::Index>& idx,
                              const Eigen::VectorXd& beta) {
  const int stride = std::max(1, config.harmonic_step);
  const int harmonics = std::min(config.harmonics, sums.harmonics());
  int best_k = 0;
  double best = 0.0;
  for (int k = stride; k <= harmonics; k += stride) {
    if (std::find(chosen.begin(), chosen.end(), k) != chosen.end()) continue;
    double c[2];
    for (int part = 0; part < 2; ++part) {
      const Eigen::Index j = 2 * k - 1 + part;
      c[part] = sums.rhs(j);
      for (size_t i = 0; i < idx.size(); ++i) {
        c[part] -= sums.gram(j, idx[i]) * beta(static_cast<Eigen::Index>(i));
      }
    }
    const double strength = c[0] * c[0] + c[1] * c[1];
    if (strength > best * (1 + 1e-12)) {
      best = strength;
      best_k = k;
    }
  }
  return best_k;
}

}  // namespace

std::vector<FremenModel> FitPath(const FremenNormalEquations& sums, const FremenConfig& config) {
  const int max_order = std::max(0, config.max_order);
  std::vector<FremenModel> path;
  std::vector<int> chosen;
  // Below a microsecond of looking there is nothing but what rounding left of samples taken out.
  const double w = sums.weight() > 1e-6 ? sums.weight() : 0.0;
  Eigen::VectorXd beta = Eigen::VectorXd::Constant(1, w > 0 ? sums.rhs(0) / w : 0.0);
  path.push_back(ModelOf(config, chosen, beta));
  while (w > 0 && static_cast<int>(chosen.size()) < max_order) {
    const int k = StrongestResidualHarmonic(sums, config, chosen, FeaturesOf(chosen), beta);
    if (k == 0) break;
    chosen.push_back(k);
    const std::vector<Eigen::Index> idx = FeaturesOf(chosen);
    const auto n = static_cast<Eigen::Index>(idx.size());
    Eigen::MatrixXd normal(n, n);
    Eigen::VectorXd right(n);
    for (Eigen::Index r = 0; r < n; ++r) {
      right(r) = sums.rhs(idx[static_cast<size_t>(r)]);
      for (Eigen::Index c = 0; c < n; ++c) {
        normal(r, c) = sums.gram(idx[static_cast<size_t>(r)], idx[static_cast<size_t>(c)]);
      }
    }
    for (Eigen::Index d = 1; d < n; ++d) normal(d, d) += 1e-3 * w;
    beta = normal.ldlt().solve(right);
    path.push_back(ModelOf(config, chosen, beta));
  }
  while (static_cast<int>(path.size()) <= max_order) path.push_back(path.back());
  return path;
}

double SquaredError(const FremenModel& model, const FremenNormalEquations& sums) {
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(sums.rhs.size());
  if (beta.size() == 0) return 0.0;
  beta(0) = model.mean();
  for (const FremenComponent& c : model.components()) {
    const auto k = static_cast<Eigen::Index>(std::lround(model.base_period_s() / c.period_s));
    if (k < 1 || 2 * k >= beta.size()) continue;
    beta(2 * k - 1) += c.amplitude * std::cos(c.phase);
    beta(2 * k) -= c.amplitude * std::sin(c.phase);
  }
  const double sse = sums.yy - 2.0 * beta.dot(sums.rhs) + beta.dot(sums.gram * beta);
  return std::max(0.0, sse);
}

FremenConfig SupportedConfig(FremenConfig config, const FremenNormalEquations& sums) {
  constexpr double kWeek = 7 * 86400.0;
  if (std::abs(config.base_period_s - kWeek) > 1.0) return config;
  const double total = sums.weight();
  for (const double w : sums.weekday_weight) {
    if (!(w > 1e-9 * total)) config.harmonic_step = 7;
  }
  return config;
}

FremenCrossValidation CrossValidateOrder(std::span<const FremenNormalEquations> folds,
                                         const FremenConfig& config) {
  FremenCrossValidation cv;
  cv.squared_error.assign(static_cast<size_t>(std::max(0, config.max_order)) + 1, 0.0);
  cv.scored.assign(folds.size(), false);
  if (folds.empty()) return cv;
  FremenNormalEquations all(folds[0].harmonics());
  for (const FremenNormalEquations& f : folds) all += f;
  for (size_t f = 0; f < folds.size(); ++f) {
    const FremenNormalEquations& test = folds[f];
    FremenNormalEquations train = all;
    train -= test;
    // Rounding can leave a sliver of weight where a fold took out all there was.
    if (!(test.weight() > 1e-9 * all.weight()) || !(train.weight() > 1e-9 * all.weight())) {
      continue;
    }
    const std::vector<FremenModel> path = FitPath(train, SupportedConfig(config, train));
    for (size_t order = 0; order < path.size(); ++order) {
      cv.squared_error[order] += SquaredError(path[order], test);
    }
    cv.scored_weight += test.weight();
    cv.scored_samples += test.samples;
    cv.scored[f] = true;
  }
  if (!(cv.scored_weight > 0)) return cv;
  for (size_t order = 1; order < cv.squared_error.size(); ++order) {
    if (cv.squared_error[order] < cv.squared_error[static_cast<size_t>(cv.order)] * (1 - 1e-9)) {
      cv.order = static_cast<int>(order);
    }
  }
  return cv;
}

FremenModel FitFremen(const std::vector<PresenceSample>& samples, FremenConfig config) {
  std::vector<FremenNormalEquations> folds(maps::PresenceMoments::kFolds,
                                           FremenNormalEquations(config.harmonics));
  FremenNormalEquations all(config.harmonics);
  for (const PresenceSample& s : samples) {
    folds[static_cast<size_t>(maps::PresenceMoments::FoldOf(s.t))].Add(s, config.base_period_s);
    all.Add(s, config.base_period_s);
  }
  config = SupportedConfig(config, all);
  const int order = CrossValidateOrder(folds, config).order;
  FremenModel model(config);
  model.Add(samples);
  const FremenModel fit = FitPath(all, config)[static_cast<size_t>(order)];
  model.SetFit(fit.mean(), fit.components());
  return model;
}

}  // namespace cleanmap::planning

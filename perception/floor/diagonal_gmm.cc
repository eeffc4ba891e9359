#include "perception/floor/diagonal_gmm.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

int WidestDimension(const std::vector<double>& samples, int dims, size_t n) {
  int widest = 0;
  double widest_var = -1;
  for (int d = 0; d < dims; ++d) {
    double s = 0, s2 = 0;
    for (size_t i = 0; i < n; ++i) {
      const double v = samples[i * static_cast<size_t>(dims) + static_cast<size_t>(d)];
      s += v, s2 += v * v;
    }
    const double var = s2 / static_cast<double>(n) - std::pow(s / static_cast<double>(n), 2);
    if (var > widest_var) widest_var = var, widest = d;
  }
  return widest;
}

// Components at the quantiles (2m + 1) / 2K of the widest dimension, each with the data's
// variance over K per dimension.
GmmStatistics QuantileStart(const std::vector<double>& samples, int dims, int components) {
  const size_t n = samples.size() / static_cast<size_t>(dims);
  const int widest = WidestDimension(samples, dims, n);
  std::vector<std::pair<double, size_t>> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = {samples[i * dims + widest], i};
  std::sort(order.begin(), order.end());
  GmmStatistics s;
  s.dims = dims;
  s.count.assign(static_cast<size_t>(components), static_cast<double>(n) / components);
  s.sum.resize(static_cast<size_t>(components * dims));
  s.sum_squares.resize(s.sum.size());
  for (int d = 0; d < dims; ++d) {
    double mean = 0, sq = 0;
    for (size_t i = 0; i < n; ++i)
      mean += samples[i * dims + d], sq += std::pow(samples[i * dims + d], 2);
    mean /= static_cast<double>(n);
    const double var = std::max(0.0, sq / static_cast<double>(n) - mean * mean) / components;
    for (int k = 0; k < components; ++k) {
      const size_t row = order[static_cast<size_t>((2 * k + 1)) * n / (2 * components)].second;
      const double m = samples[row * dims + d];
      const double c = s.count[static_cast<size_t>(k)];
      s.sum[static_cast<size_t>(k * dims + d)] = c * m;
      s.sum_squares[static_cast<size_t>(k * dims + d)] = c * (var + m * m);
    }
  }
  return s;
}

// best[i] = min(best[i], sum_d (x_d[i] - m_d)^2 iv_d / 2 - lw) over four planes `stride` apart.
void BestOfFour(const float* planes, size_t stride, const double* mean, const double* inv_var,
                float lw, size_t n, float* __restrict best) {
  const float* __restrict x0 = planes, * __restrict x1 = planes + stride, * __restrict x2 = planes + 2 * stride, * __restrict x3 = planes + 3 * stride;
  float m[4], h[4];
  for (int d = 0; d < 4; ++d) {
    m[d] = static_cast<float>(mean[d]);
    h[d] = static_cast<float>(0.5 * inv_var[d]);
  }
  for (size_t i = 0; i < n; ++i) {
    const float d0 = x0[i] - m[0], d1 = x1[i] - m[1], d2 = x2[i] - m[2], d3 = x3[i] - m[3];
    const float q = d0 * d0 * h[0] + d1 * d1 * h[1] + d2 * d2 * h[2] + d3 * d3 * h[3];
    best[i] = std::min(best[i], q - lw);
  }
}

}  // namespace

DiagonalGmm DiagonalGmm::Fit(const std::vector<double>& samples, int dims,
                             const DiagonalGmmConfig& c) {
  if (dims < 1 || samples.size() % static_cast<size_t>(dims) != 0) {
    throw InvalidInput("mixture samples must be whole rows of dims values");
  }
  if (c.components < 1 || c.iterations < 1 || !(c.min_variance > 0)) {
    throw InvalidInput("a mixture needs >= 1 component, >= 1 iteration and min_variance > 0");
  }
  const size_t n = samples.size() / static_cast<size_t>(dims);
  if (n < static_cast<size_t>(c.components)) {
    throw InvalidInput("a mixture needs at least as many samples as components");
  }
  DiagonalGmm model = FromStatistics(QuantileStart(samples, dims, c.components), c.min_variance);
  for (int it = 0; it < c.iterations; ++it) {
    model = FromStatistics(model.Statistics(samples), c.min_variance);
  }
  return model;
}

DiagonalGmm DiagonalGmm::FromStatistics(const GmmStatistics& s, double min_variance) {
  DiagonalGmm m;
  m.dims_ = s.dims;
  double total = 0;
  for (double c : s.count) total += c;
  // Every component is kept, in order, so statistics of later samples line up with these; one
  // that explains nothing keeps a negligible weight and a unit spread.
  for (size_t k = 0; k < s.count.size(); ++k) {
    const double c = s.count[k];
    const bool alive = c > 1e-9 * total && c > 0;
    m.weight_.push_back(alive ? c / total : 1e-12);
    for (int d = 0; d < s.dims; ++d) {
      const double mean = alive ? s.sum[k * s.dims + d] / c : 0.0;
      m.mean_.push_back(mean);
      m.var_.push_back(
          alive ? std::max(min_variance, s.sum_squares[k * s.dims + d] / c - mean * mean) : 1.0);
    }
  }
  m.Precompute();
  return m;
}

void DiagonalGmm::Precompute() {
  log_norm_.clear();
  inv_var_.clear();
  log_weight_.clear();
  for (int k = 0; k < components(); ++k) {
    double log_det = 0;
    for (int d = 0; d < dims_; ++d) {
      log_det += std::log(variance(k, d));
      inv_var_.push_back(1.0 / variance(k, d));
    }
    log_norm_.push_back(std::log(weight(k)) - 0.5 * (dims_ * std::log(2 * M_PI) + log_det));
    log_weight_.push_back(std::log(weight(k)));
  }
}

double DiagonalGmm::ComponentLog(int k, const double* x) const {
  double q = 0;
  for (int d = 0; d < dims_; ++d) {
    const double e = x[d] - mean_[static_cast<size_t>(k * dims_ + d)];
    q += e * e * inv_var_[static_cast<size_t>(k * dims_ + d)];
  }
  return log_norm_[static_cast<size_t>(k)] - 0.5 * q;
}

double DiagonalGmm::LogDensityOfBest(const double* x, int* best) const {
  double top = -1e300;
  for (int k = 0; k < components(); ++k) {
    const double l = ComponentLog(k, x);
    if (l > top) {
      top = l;
      if (best) *best = k;
    }
  }
  return top;
}

double DiagonalGmm::Surprise(const double* x) const {
  double best = 1e300;
  for (int k = 0; k < components(); ++k) {
    double q = 0;
    for (int d = 0; d < dims_; ++d) {
      const double e = x[d] - mean_[static_cast<size_t>(k * dims_ + d)];
      q += e * e * inv_var_[static_cast<size_t>(k * dims_ + d)];
    }
    best = std::min(best, 0.5 * q - log_weight_[static_cast<size_t>(k)]);
  }
  return best;
}

void DiagonalGmm::SurpriseOfPlanes(const float* planes, size_t count, float* out) const {
  // Chunks small enough that the running minimum and a component's distances stay in L1.
  constexpr size_t kChunk = 512;
  float q[kChunk];
  for (size_t start = 0; start < count; start += kChunk) {
    const size_t n = std::min(kChunk, count - start);
    float* best = out + start;
    std::fill(best, best + n, 3.0e38f);
    for (int k = 0; k < components(); ++k) {
      const auto lw = static_cast<float>(log_weight_[static_cast<size_t>(k)]);
      if (dims_ == 4) {  // the floor's features: one pass, the same sums in the same order
        BestOfFour(planes + start, count, &mean_[static_cast<size_t>(k * 4)],
                   &inv_var_[static_cast<size_t>(k * 4)], lw, n, best);
        continue;
      }
      std::fill(q, q + n, 0.0f);
      for (int d = 0; d < dims_; ++d) {
        const float* x = planes + static_cast<size_t>(d) * count + start;
        const auto m = static_cast<float>(mean_[static_cast<size_t>(k * dims_ + d)]);
        const auto half_iv = static_cast<float>(0.5 * inv_var_[static_cast<size_t>(k * dims_ + d)]);
        for (size_t i = 0; i < n; ++i) q[i] += (x[i] - m) * (x[i] - m) * half_iv;
      }
      for (size_t i = 0; i < n; ++i) best[i] = std::min(best[i], q[i] - lw);
    }
  }
}

double DiagonalGmm::LogDensity(const double* x) const {
  const double top = LogDensityOfBest(x);
  double sum = 0;
  for (int k = 0; k < components(); ++k) sum += std::exp(ComponentLog(k, x) - top);
  return top + std::log(sum);
}

GmmStatistics DiagonalGmm::Statistics(const std::vector<double>& samples) const {
  GmmStatistics s;
  s.dims = dims_;
  const auto k_count = static_cast<size_t>(components());
  s.count.assign(k_count, 0.0);
  s.sum.assign(k_count * dims_, 0.0);
  s.sum_squares.assign(k_count * dims_, 0.0);
  std::vector<double> r(k_count);
  for (size_t i = 0; i + dims_ <= samples.size(); i += dims_) {
    const double* x = &samples[i];
    double top = -1e300;
    for (int k = 0; k < components(); ++k) top = std::max(top, r[k] = ComponentLog(k, x));
    double total = 0;
    for (double& v : r) total += v = std::exp(v - top);
    for (size_t k = 0; k < k_count; ++k) {
      const double w = r[k] / total;
      s.count[k] += w;
      for (int d = 0; d < dims_; ++d) {
        s.sum[k * dims_ + d] += w * x[d];
        s.sum_squares[k * dims_ + d] += w * x[d] * x[d];
      }
    }
  }
  return s;
}

}  // namespace cleanmap::perception

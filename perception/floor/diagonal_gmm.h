// A Gaussian mixture with diagonal covariances in a few dimensions, fitted by EM: the floor's
// appearance model (and the reference dirt detector's per-channel mixtures). Written here rather
// than OpenCV's ml::EM because the floor needs its sufficient statistics (to carry a model from
// frame to frame) and a fit that costs a fraction of a millisecond; ml::EM is the cross-check in
// the test.
#pragma once

#include <cstddef>
#include <vector>

namespace cleanmap::perception {

struct DiagonalGmmConfig {
  int components = 6;
  int iterations = 8;
  double min_variance = 1e-4;  // per dimension: no component collapses onto one value
};

// Per component: the weighted count and the sums of x and x^2 of the samples it explains.
struct GmmStatistics {
  int dims = 0;
  std::vector<double> count, sum, sum_squares;  // components; components x dims (twice)
};

class DiagonalGmm {
 public:
  DiagonalGmm() = default;
  // Samples are row-major, `dims` values each. Starts from quantiles of the dimension with the
  // largest variance (deterministic, no k-means), E-step first.
  static DiagonalGmm Fit(const std::vector<double>& samples, int dims,
                         const DiagonalGmmConfig& config);
  // The mixture that statistics describe (components with no weight are dropped).
  static DiagonalGmm FromStatistics(const GmmStatistics& statistics, double min_variance);

  // One E-step over the samples: what each component explains of them.
  GmmStatistics Statistics(const std::vector<double>& samples) const;

  double LogDensity(const double* x) const;  // log sum_k w_k N(x; mean_k, var_k)
  // max_k log(w_k N_k(x)): the mixture's log density up to log(K), without exponentials.
  double LogDensityOfBest(const double* x, int* best = nullptr) const;

  // min_k (q_k(x) / 2 - log w_k), q_k the squared Mahalanobis distance: the negative log
  // density without each component's normalisation, so that its scale does not depend on how
  // tight the components are.
  double Surprise(const double* x) const;
  // Surprise of `count` points given as `dims` planes of `count` floats each (plane d's value i at
  // planes[d * count + i]), into out[0..count): a whole image at once, in single precision, laid
  // out so that the compiler vectorises it.
  void SurpriseOfPlanes(const float* planes, size_t count, float* out) const;

  int dims() const { return dims_; }
  int components() const { return static_cast<int>(weight_.size()); }
  bool empty() const { return weight_.empty(); }
  double weight(int k) const { return weight_[static_cast<size_t>(k)]; }
  double mean(int k, int d) const { return mean_[static_cast<size_t>(k * dims_ + d)]; }
  double variance(int k, int d) const { return var_[static_cast<size_t>(k * dims_ + d)]; }

 private:
  void Precompute();
  double ComponentLog(int k, const double* x) const;

  int dims_ = 0;
  std::vector<double> weight_, mean_, var_;
  std::vector<double> log_norm_, inv_var_,
      log_weight_;  // log(w_k) - log((2 pi)^(d/2) prod sqrt(var)); 1/var
};

}  // namespace cleanmap::perception

#include "perception/floor/floor_model.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <random>

#include "common/errors.h"

namespace cleanmap::perception {
namespace {

struct Sample {
  Eigen::Vector3d p;
  double sigma;
};

// Least-squares plane through the points (PCA), oriented with the camera above it.
void FitPlane(const std::vector<const Sample*>& points, FloorModel* model) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Sample* s : points) mean += s->p;
  mean /= static_cast<double>(points.size());
  // The scatter's upper triangle by hand (it runs over every inlier twice a frame).
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (const Sample* s : points) {
    const Eigen::Vector3d e = s->p - mean;
    xx += e.x() * e.x(), xy += e.x() * e.y(), xz += e.x() * e.z();
    yy += e.y() * e.y(), yz += e.y() * e.z(), zz += e.z() * e.z();
  }
  Eigen::Matrix3d scatter;
  scatter << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  Eigen::Vector3d n = eigen.eigenvectors().col(0);
  double d = n.dot(mean);
  if (d > 0) n = -n, d = -d;  // the camera (origin) is on the positive side
  model->normal = n;
  model->offset = d;
}

void SetAxes(FloorModel* model) {
  // Plane axes: s along the camera's x projected into the plane, t completes the frame.
  Eigen::Vector3d s = Eigen::Vector3d::UnitX() - model->normal * model->normal.x();
  if (s.norm() < 1e-6) s = Eigen::Vector3d::UnitZ() - model->normal * model->normal.z();
  model->axis_s = s.normalized();
  model->axis_t = model->normal.cross(model->axis_s).normalized();
}

}  // namespace

std::optional<Eigen::Vector3d> FloorModel::Intersect(const CameraIntrinsics& k, double u,
                                                     double v) const {
  // Height(lambda r) is a quadratic in lambda: -a lambda^2 + b lambda - c = 0, solved exactly.
  const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
  const double rs = axis_s.dot(ray), rt = axis_t.dot(ray);
  const auto& q = quadratic;
  const double a = q(3) * rs * rs + q(4) * rs * rt + q(5) * rt * rt;
  const double b = normal.dot(ray) - q(1) * rs - q(2) * rt;
  const double c = offset + q(0);
  double lambda;
  if (std::abs(a) < 1e-12) {
    if (std::abs(b) < 1e-12) return std::nullopt;
    lambda = c / b;
  } else {
    const double disc = b * b - 4 * a * c;
    if (disc < 0) return std::nullopt;
    // The root that tends to the plane's c / b as the curvature vanishes.
    lambda = 2 * c / (b + std::copysign(std::sqrt(disc), b));
  }
  if (!(lambda > 0) || !std::isfinite(lambda)) return std::nullopt;
  return lambda * ray;
}

namespace {

// Every stride-th pixel with depth within range, back-projected, with its depth noise.
std::vector<Sample> DepthSamples(const DepthImage& depth, const CameraIntrinsics& k,
                                 const MaskImage& ignore, const FloorModelConfig& c) {
  const int stride = std::max(1, c.sample_stride_px);
  std::vector<Sample> samples;
  for (int v = stride / 2; v < depth.height; v += stride) {
    for (int u = stride / 2; u < depth.width; u += stride) {
      const uint16_t mm = depth.At(u, v);
      if (mm == 0 || (!ignore.empty() && ignore.At(u, v) != 0)) continue;
      const double z = mm / 1000.0;
      if (z > c.max_range_m) continue;
      samples.push_back({BackProject(k, u, v, z), c.noise.Sigma(z)});
    }
  }
  return samples;
}

// RANSAC over triples. Adaptive: stops once enough triples were drawn to have found an
// all-inlier one with 99.9 % confidence, given the best inlier share so far. A hypothesis is
// scored on an even spread of at most kScoringSamples samples: the winner is only a start for
// the least-squares refinement over all of them, and a thousand points tell a floor-sized
// plane from the others as well as ten thousand.
FloorModel RansacPlane(const std::vector<Sample>& samples, const FloorModelConfig& c) {
  constexpr size_t kScoringSamples = 1000;
  std::vector<Sample> scoring;
  const size_t every = (samples.size() + kScoringSamples - 1) / kScoringSamples;
  for (size_t i = 0; i < samples.size(); i += every) scoring.push_back(samples[i]);
  std::mt19937 rng(c.seed);
  std::uniform_int_distribution<size_t> pick(0, samples.size() - 1);
  FloorModel best;
  int best_count = -1;
  int needed = c.ransac_iterations;
  for (int it = 0; it < std::min(needed, c.ransac_iterations); ++it) {
    const Eigen::Vector3d a = samples[pick(rng)].p, b = samples[pick(rng)].p,
                          e = samples[pick(rng)].p;
    Eigen::Vector3d n = (b - a).cross(e - a);
    if (n.norm() < 1e-9) continue;
    n.normalize();
    const double d = n.dot(a);
    int count = 0;
    for (const Sample& s : scoring) count += std::abs(n.dot(s.p) - d) <= c.inlier_sigmas * s.sigma;
    if (count > best_count) {
      best_count = count;
      best.normal = d > 0 ? Eigen::Vector3d(-n) : n;
      best.offset = d > 0 ? -d : d;
      const double w = static_cast<double>(count) / static_cast<double>(scoring.size());
      if (w > 0.05) {
        needed = std::max(
            20, static_cast<int>(std::ceil(std::log(1e-3) / std::log(1.0 - std::pow(w, 3)))));
      }
    }
  }
  return best;
}

std::vector<const Sample*> Inliers(const std::vector<Sample>& samples, const FloorModel& m,
                                   double inlier_sigmas) {
  std::vector<const Sample*> inliers;
  for (const Sample& s : samples) {
    if (std::abs(m.Height(s.p)) <= inlier_sigmas * s.sigma) inliers.push_back(&s);
  }
  return inliers;
}

// Weighted least squares of the quadratic correction over the plane's (s, t) axes. The normal
// equations' upper triangle is summed by hand: this runs over every inlier three times a frame.
Eigen::Matrix<double, 6, 1> FitQuadratic(const std::vector<const Sample*>& inliers,
                                         const FloorModel& m) {
  double ata[6][6] = {}, atb[6] = {};
  for (const Sample* s : inliers) {
    const double ps = m.axis_s.dot(s->p), pt = m.axis_t.dot(s->p);
    const double terms[6] = {1, ps, pt, ps * ps, ps * pt, pt * pt};
    const double w = 1.0 / (s->sigma * s->sigma);
    const double wb = w * (m.normal.dot(s->p) - m.offset);
    for (int r = 0; r < 6; ++r) {
      const double wr = w * terms[r];
      for (int c = r; c < 6; ++c) ata[r][c] += wr * terms[c];
      atb[r] += wb * terms[r];
    }
  }
  Eigen::Matrix<double, 6, 6> a;
  Eigen::Matrix<double, 6, 1> b;
  for (int r = 0; r < 6; ++r) {
    b(r) = atb[r];
    for (int c = 0; c < 6; ++c) a(r, c) = c >= r ? ata[r][c] : ata[c][r];
  }
  return a.fullPivLu().solve(b);
}

}  // namespace

FloorModel FitFloor(const DepthImage& depth, const CameraIntrinsics& k, const MaskImage& ignore,
                    const FloorModelConfig& c) {
  if (depth.empty()) throw InvalidInput("the depth image is empty");
  if (!ignore.empty() && (ignore.width != depth.width || ignore.height != depth.height)) {
    throw InvalidInput("the ignore mask must have the depth image's size");
  }
  const std::vector<Sample> samples = DepthSamples(depth, k, ignore, c);
  if (samples.size() < 30) {
    throw InvalidInput("the depth image has too few valid pixels within " +
                       std::to_string(c.max_range_m) + " m to find the floor");
  }
  FloorModel best = RansacPlane(samples, c);
  // Refine: least squares on the inliers, then (curved) the quadratic correction, each time
  // re-selecting the inliers against the current surface.
  std::vector<const Sample*> inliers = Inliers(samples, best, c.inlier_sigmas);
  for (int pass = 0; pass < 2 && inliers.size() >= 3; ++pass) {
    FitPlane(inliers, &best);
    best.quadratic.setZero();
    inliers = Inliers(samples, best, c.inlier_sigmas);
  }
  SetAxes(&best);
  for (int pass = 0; c.curved && pass < 3 && inliers.size() >= 6; ++pass) {
    best.quadratic = FitQuadratic(inliers, best);
    inliers = Inliers(samples, best, c.inlier_sigmas);
  }
  best.inliers = static_cast<int>(inliers.size());
  best.inlier_fraction = static_cast<double>(inliers.size()) / static_cast<double>(samples.size());
  if (best.inlier_fraction < c.min_inlier_fraction) {
    throw InvalidInput("no floor plane: only " +
                       std::to_string(static_cast<int>(100 * best.inlier_fraction)) +
                       " % of the depth pixels fit one");
  }
  return best;
}

}  // namespace cleanmap::perception

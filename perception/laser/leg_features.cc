#include "perception/laser/leg_features.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace cleanmap::perception {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::vector<ScanSegment> SegmentScan(const LaserScan& scan, const SegmentationConfig& config) {
  std::vector<ScanSegment> segments;
  // Segments as runs of valid beams [first, last]; a beam without return does not split a run
  // by itself (its neighbours may still belong together), distance between returns does.
  std::vector<size_t> valid;
  for (size_t k = 0; k < scan.ranges.size(); ++k) {
    if (scan.Valid(k)) valid.push_back(k);
  }
  size_t begin = 0;
  for (size_t v = 0; v < valid.size(); ++v) {
    const bool last =
        v + 1 == valid.size() ||
        (scan.Point(valid[v + 1]) - scan.Point(valid[v])).norm() > config.jump_distance_m;
    if (!last) continue;
    const size_t n = v - begin + 1;
    if (n >= static_cast<size_t>(config.min_points)) {
      ScanSegment s;
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (size_t k = begin; k <= v; ++k) {
        s.points.push_back(scan.Point(valid[k]));
        sum += s.points.back();
      }
      if ((s.points.front() - s.points.back()).norm() <= config.max_width_m) {
        s.centroid = sum / static_cast<double>(n);
        segments.push_back(std::move(s));
      }
    }
    begin = v + 1;
  }
  return segments;
}

LegFeatures ComputeLegFeatures(const ScanSegment& s) {
  const auto& pts = s.points;
  const size_t n = pts.size();
  const double count = static_cast<double>(n);
  LegFeatures f{};
  // Spread around the centroid and the median.
  double var = 0;
  std::vector<double> xs, ys;
  for (const auto& p : pts) {
    var += (p - s.centroid).squaredNorm();
    xs.push_back(p.x());
    ys.push_back(p.y());
  }
  const Eigen::Vector2d median(Median(xs), Median(ys));
  std::vector<double> deviation;
  for (const auto& p : pts) deviation.push_back((p - median).norm());
  // Linearity: residual of the total least squares line through the centroid.
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) scatter += (p - s.centroid) * (p - s.centroid).transpose();
  const double linearity = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvalues()(0);
  // Circularity: algebraic circle fit x^2 + y^2 + D x + E y + F = 0, then geometric residual.
  Eigen::MatrixXd a(n, 3);
  Eigen::VectorXd b(n);
  for (size_t k = 0; k < n; ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    a(i, 0) = pts[k].x();
    a(i, 1) = pts[k].y();
    a(i, 2) = 1.0;
    b(i) = -(pts[k].squaredNorm());
  }
  const Eigen::Vector3d def = a.colPivHouseholderQr().solve(b);
  const Eigen::Vector2d centre(-def(0) / 2, -def(1) / 2);
  const double r2 = centre.squaredNorm() - def(2);
  const double radius = r2 > 0 ? std::min(std::sqrt(r2), 10.0) : 10.0;
  double circularity = 0;
  for (const auto& p : pts) {
    const double e = (p - centre).norm() - radius;
    circularity += e * e;
  }
  // Boundary: length, regularity, curvature and turning between consecutive points.
  std::vector<double> steps;
  for (size_t k = 1; k < n; ++k) steps.push_back((pts[k] - pts[k - 1]).norm());
  double length = 0;
  for (double d : steps) length += d;
  const double mean_step = steps.empty() ? 0 : length / static_cast<double>(steps.size());
  double regularity = 0;
  for (double d : steps) regularity += (d - mean_step) * (d - mean_step);
  regularity = steps.empty() ? 0 : std::sqrt(regularity / static_cast<double>(steps.size()));
  double curvature = 0, turning = 0;
  int triples = 0;
  for (size_t k = 1; k + 1 < n; ++k) {
    const Eigen::Vector2d u = pts[k] - pts[k - 1], v = pts[k + 1] - pts[k];
    const Eigen::Vector2d w = pts[k + 1] - pts[k - 1];
    const double area2 = std::abs(u.x() * v.y() - u.y() * v.x());
    const double denom = u.norm() * v.norm() * w.norm();
    if (denom > 1e-12) curvature += 2 * area2 / denom;  // 1 / circumradius
    turning += std::abs(std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v)));
    ++triples;
  }
  f[0] = static_cast<float>(count);
  f[1] = static_cast<float>((pts.front() - pts.back()).norm());
  f[2] = static_cast<float>(linearity);
  f[3] = static_cast<float>(circularity);
  f[4] = static_cast<float>(radius);
  f[5] = static_cast<float>(length);
  f[6] = static_cast<float>(regularity);
  f[7] = static_cast<float>(triples ? curvature / triples : 0);
  f[8] = static_cast<float>(triples ? turning / triples : 0);
  f[9] = static_cast<float>(std::sqrt(var / count));
  f[10] = static_cast<float>(Median(deviation));
  f[11] = static_cast<float>(s.centroid.norm());
  return f;
}

}  // namespace cleanmap::perception

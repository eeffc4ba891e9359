#include "sim/crowd_space.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cleanmap::sim {

bool PositionAt(const std::vector<TruthPoint>& points, double t, Eigen::Vector2d* at) {
  if (points.empty() || t < points.front().t || t > points.back().t) return false;
  const auto b = std::lower_bound(points.begin(), points.end(), t,
                                  [](const TruthPoint& q, double v) { return q.t < v; });
  if (b == points.begin()) {
    *at = {b->x, b->y};
    return true;
  }
  const TruthPoint& a = *(b - 1);
  const double f = b->t > a.t ? (t - a.t) / (b->t - a.t) : 0.0;
  *at = {a.x + f * (b->x - a.x), a.y + f * (b->y - a.y)};
  return true;
}

namespace {

int64_t Key(int64_t cx, int64_t cy) { return (cx << 32) ^ (cy & 0xffffffff); }

}  // namespace

int64_t CrowdSpace::CellKey(double x, double y) const {
  return Key(static_cast<int64_t>(std::floor(x / cell_m_)),
             static_cast<int64_t>(std::floor(y / cell_m_)));
}

void CrowdSpace::Add(const PersonTrack& person) {
  int64_t last_second = std::numeric_limits<int64_t>::min(), last_cell = 0;
  for (const TruthPoint& q : person.points) {
    const auto second = static_cast<int64_t>(std::floor(q.t));
    const int64_t cell = CellKey(q.x, q.y);
    if (second == last_second && cell == last_cell) continue;
    std::vector<const PersonTrack*>& here = by_second_[second][cell];
    if (here.empty() || here.back() != &person) here.push_back(&person);
    oldest_ = std::min(oldest_, second);
    last_second = second, last_cell = cell;
  }
}

template <typename Visit>
void CrowdSpace::ForEachNear(int64_t second, const Eigen::Vector2d& p, Visit visit) const {
  const auto cells = by_second_.find(second);
  if (cells == by_second_.end()) return;
  // The cells a disc of half a cell around p reaches: one to four of them.
  const auto cell_of = [&](double v) { return static_cast<int64_t>(std::floor(v / cell_m_)); };
  const double reach = 0.5 * cell_m_;
  for (int64_t cx = cell_of(p.x() - reach); cx <= cell_of(p.x() + reach); ++cx) {
    for (int64_t cy = cell_of(p.y() - reach); cy <= cell_of(p.y() + reach); ++cy) {
      const auto cell = cells->second.find(Key(cx, cy));
      if (cell == cells->second.end()) continue;
      for (const PersonTrack* other : cell->second) visit(*other);
    }
  }
}

double CrowdSpace::Clearance(double t, const Eigen::Vector2d& p, double radius) const {
  double clearance = std::numeric_limits<double>::infinity();
  ForEachNear(static_cast<int64_t>(std::floor(t)), p, [&](const PersonTrack& other) {
    Eigen::Vector2d q;
    if (PositionAt(other.points, t, &q)) {
      clearance = std::min(clearance, (q - p).norm() - radius - other.radius);
    }
  });
  return clearance;
}

double CrowdSpace::ClearanceOver(double from, double to, const Eigen::Vector2d& p,
                                 double radius) const {
  std::vector<const PersonTrack*> near;
  for (auto s = static_cast<int64_t>(std::floor(from)); s <= static_cast<int64_t>(to); ++s) {
    ForEachNear(s, p, [&](const PersonTrack& other) { near.push_back(&other); });
  }
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  double clearance = std::numeric_limits<double>::infinity();
  for (const PersonTrack* other : near) {
    auto q = std::lower_bound(other->points.begin(), other->points.end(), from,
                              [](const TruthPoint& a, double v) { return a.t < v; });
    for (; q != other->points.end() && q->t <= to; ++q) {
      const double gap = std::hypot(q->x - p.x(), q->y - p.y()) - radius - other->radius;
      clearance = std::min(clearance, gap);
    }
  }
  return clearance;
}

void CrowdSpace::ForgetBefore(double t) {
  const auto second = static_cast<int64_t>(std::floor(t));
  for (; oldest_ < second && !by_second_.empty(); ++oldest_) by_second_.erase(oldest_);
  if (by_second_.empty()) oldest_ = std::numeric_limits<int64_t>::max();
}

}  // namespace cleanmap::sim

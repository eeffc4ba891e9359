// Where the people simulated so far are, second by second, so that a later arrival can keep clear
// of everyone before them: real people sidestep, slow down or wait rather than walk through one
// another, and a lidar cannot tell two bodies that overlap apart.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "sim/crowd.h"

namespace cleanmap::sim {

// A person's position at time t, interpolated between their samples; false outside them.
bool PositionAt(const std::vector<TruthPoint>& points, double t, Eigen::Vector2d* at);

class CrowdSpace {
 public:
  // `reach_m`: how far from a query point a person's samples are looked for. People are filed
  // under the cells of their samples, which are up to a step of walking (0.65 m at 1.3 m/s and
  // 0.5 s) from where they are between them, so some within 0.75 m are missed at 1 m; at 1.5 m
  // none are, and the overlaps left change little (55 % fewer than without keeping clear either
  // way), so 1 m stays, the reach the simulated missions were measured with.
  explicit CrowdSpace(double reach_m = 1.0) : cell_m_(2 * reach_m) {}

  // `person` (its points sorted by time) must stay where it is while the space knows it.
  void Add(const PersonTrack& person);
  // The gap between a body of `radius` centred at p and the nearest other body at time t (centre
  // distance minus both radii, negative where they overlap); infinity if nobody has samples
  // within reach then (some farther may be seen too).
  double Clearance(double t, const Eigen::Vector2d& p, double radius) const;
  // The smallest such gap for a body standing at p over [from, to], at the samples of everyone
  // who passes near it then; infinity if nobody does.
  double ClearanceOver(double from, double to, const Eigen::Vector2d& p, double radius) const;
  // Nobody asks about times before t any more.
  void ForgetBefore(double t);

 private:
  int64_t CellKey(double x, double y) const;

  using Cells = std::unordered_map<int64_t, std::vector<const PersonTrack*>>;
  // Calls visit(person) for each person listed during `second` in the cells within reach of p
  // (one listed in two of them: twice).
  template <typename Visit>
  void ForEachNear(int64_t second, const Eigen::Vector2d& p, Visit visit) const;

  double cell_m_;
  // Second -> map cell -> the people in it during that second; no second before `oldest_`.
  std::unordered_map<int64_t, Cells> by_second_;
  int64_t oldest_ = std::numeric_limits<int64_t>::max();
};

}  // namespace cleanmap::sim

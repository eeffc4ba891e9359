#include "perception/tracking/reidentification.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "perception/tracking/chain_joining.h"

namespace cleanmap::perception {
namespace {

double MedianOf(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

PieceAppearance SummariseLooks(std::span<const Look> looks) {
  std::vector<double> height, legs, torso;
  for (const Look& l : looks) {
    if (!std::isnan(l.height)) height.push_back(l.height);
    if (!std::isnan(l.legs)) legs.push_back(l.legs);
    if (!std::isnan(l.torso)) torso.push_back(l.torso);
  }
  PieceAppearance a;
  a.looks = static_cast<int>(torso.size());
  a.median = {MedianOf(std::move(height)), MedianOf(std::move(legs)), MedianOf(std::move(torso))};
  return a;
}

double AppearanceDistance(const PieceAppearance& a, const PieceAppearance& b,
                          const ReidentificationConfig& c) {
  const double none = std::numeric_limits<double>::infinity();
  if (a.looks < c.min_looks || b.looks < c.min_looks) return none;
  double sum = 0.0;
  int fields = 0;
  auto add = [&](double x, double y, double sigma) {
    if (std::isnan(x) || std::isnan(y)) return;
    sum += (x - y) * (x - y) / (sigma * sigma);
    ++fields;
  };
  add(a.median.torso, b.median.torso, c.torso_sigma);
  if (fields == 0) return none;
  add(a.median.legs, b.median.legs, c.legs_sigma);
  add(a.median.height, b.median.height, c.height_sigma_m);
  return std::sqrt(sum / fields);
}

std::vector<FinishedTrack> JoinReappearances(std::vector<FinishedTrack> tracks,
                                             std::span<const PieceAppearance> appearance,
                                             const ReidentificationConfig& config) {
  std::vector<PieceAppearance> looks(appearance.begin(), appearance.end());
  looks.resize(tracks.size());
  std::vector<size_t> order(tracks.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::erase_if(order, [&](size_t k) { return tracks[k].points.empty(); });
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return tracks[a].id < tracks[b].id; });
  std::vector<FinishedTrack> sorted;
  std::vector<PieceAppearance> sorted_looks;
  for (size_t k : order) {
    sorted.push_back(std::move(tracks[k]));
    sorted_looks.push_back(looks[k]);
  }
  if (!config.enabled || sorted.size() < 2) return sorted;
  std::vector<JoinCandidate> pairs;
  for (size_t a = 0; a < sorted.size(); ++a) {
    const TrackPointEstimate& end = sorted[a].points.back();
    for (size_t b = 0; b < sorted.size(); ++b) {
      const TrackPointEstimate& start = sorted[b].points.front();
      const double gap = start.t - end.t;
      if (a == b || !(gap > 0.0) || gap > config.max_gap_s) continue;
      if (std::hypot(start.x - end.x, start.y - end.y) > config.max_speed * gap) continue;
      const double d = AppearanceDistance(sorted_looks[a], sorted_looks[b], config);
      if (d <= config.gate) pairs.push_back({d, a, b});
    }
  }
  // Two later pieces compete for an earlier one only if they overlap in time (two people at once);
  // one after the other, both may be the same person met again.
  std::vector<std::pair<double, double>> spans;
  for (const FinishedTrack& t : sorted) spans.emplace_back(t.points.front().t, t.points.back().t);
  auto overlap = [spans = std::move(spans)](size_t x, size_t y) {
    return spans[x].first <= spans[y].second && spans[y].first <= spans[x].second;
  };
  return JoinChains(std::move(sorted), std::move(pairs), config.ambiguity_ratio, overlap);
}

}  // namespace cleanmap::perception

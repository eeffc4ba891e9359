#include "perception/tracking/track_stitching.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <limits>
#include <tuple>
#include <utility>

#include "perception/tracking/chain_joining.h"

namespace cleanmap::perception {
namespace {

// Where a piece leaves off (or begins): time, position, and the mean velocity over the window.
struct PieceEnd {
  double t = 0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
};

Eigen::Vector2d PositionOf(const TrackPointEstimate& e) { return {e.x, e.y}; }

PieceEnd LastOf(const FinishedTrack& track, double window) {
  const auto& pts = track.points;
  const TrackPointEstimate& last = pts.back();
  size_t from = pts.size() - 1;
  while (from > 0 && last.t - pts[from - 1].t <= window) --from;
  const double dt = last.t - pts[from].t;
  const Eigen::Vector2d v = dt > 0.2
                                ? Eigen::Vector2d((PositionOf(last) - PositionOf(pts[from])) / dt)
                                : Eigen::Vector2d(last.vx, last.vy);
  return {last.t, PositionOf(last), v};
}

PieceEnd FirstOf(const FinishedTrack& track, double window) {
  const auto& pts = track.points;
  const TrackPointEstimate& first = pts.front();
  size_t to = 0;
  while (to + 1 < pts.size() && pts[to + 1].t - first.t <= window) ++to;
  const double dt = pts[to].t - first.t;
  const Eigen::Vector2d v = dt > 0.2
                                ? Eigen::Vector2d((PositionOf(pts[to]) - PositionOf(first)) / dt)
                                : Eigen::Vector2d(first.vx, first.vy);
  return {first.t, PositionOf(first), v};
}

// How far apart the end of one piece and the start of a later one are, as a fraction of the
// radius allowed for their gap (above 1: not one person); negative if they cannot be joined.
double JoinCost(const PieceEnd& end, const PieceEnd& start, const StitchingConfig& c) {
  const double gap = start.t - end.t;
  if (!(gap > 0.0) || gap > c.max_gap_s) return -1.0;
  const double half = std::min(0.5 * gap, c.max_extrapolation_s);
  const Eigen::Vector2d forward = end.p + end.v * half;
  const Eigen::Vector2d backward = start.p - start.v * half;
  return (forward - backward).norm() / (c.base_radius_m + c.radius_per_s * gap);
}

// Drops a pair (a, c) when some piece b could come between them, (a, b) and (b, c) both
// candidates: someone who stands in one place half hidden is lost and found again every few
// seconds, and their first piece would otherwise go straight on to their third and leave the
// second alone.
std::vector<JoinCandidate> WithoutSkips(const std::vector<JoinCandidate>& pairs, size_t n) {
  std::vector<std::pair<size_t, size_t>> candidate;
  std::vector<std::vector<size_t>> after(n);
  for (const JoinCandidate& p : pairs) {
    candidate.emplace_back(p.from, p.to);
    after[p.from].push_back(p.to);
  }
  std::sort(candidate.begin(), candidate.end());
  const auto is_candidate = [&](size_t a, size_t b) {
    return std::binary_search(candidate.begin(), candidate.end(), std::make_pair(a, b));
  };
  std::vector<JoinCandidate> kept;
  for (const JoinCandidate& p : pairs) {
    const auto& middle = after[p.from];
    if (std::none_of(middle.begin(), middle.end(),
                     [&](size_t b) { return is_candidate(b, p.to); })) {
      kept.push_back(p);
    }
  }
  return kept;
}

}  // namespace

std::vector<FinishedTrack> StitchTracks(std::vector<FinishedTrack> tracks,
                                        const StitchingConfig& config) {
  std::erase_if(tracks, [](const FinishedTrack& t) { return t.points.empty(); });
  std::sort(tracks.begin(), tracks.end(),
            [](const FinishedTrack& a, const FinishedTrack& b) { return a.id < b.id; });
  if (!config.enabled || tracks.size() < 2) return tracks;
  const size_t n = tracks.size();
  std::vector<PieceEnd> ends(n), starts(n);
  for (size_t k = 0; k < n; ++k) {
    ends[k] = LastOf(tracks[k], config.velocity_window_s);
    starts[k] = FirstOf(tracks[k], config.velocity_window_s);
  }
  std::vector<JoinCandidate> pairs;
  for (size_t a = 0; a < n; ++a) {
    for (size_t b = 0; b < n; ++b) {
      const double cost = a == b ? -1.0 : JoinCost(ends[a], starts[b], config);
      if (cost >= 0.0 && cost <= 1.0) pairs.push_back({cost, a, b});
    }
  }
  // Two ways on compete only if they overlap in time: pieces one after the other can both be
  // the same person's, and then they are not a reason to refuse a join (WithoutSkips).
  const Rivals overlapping = [&](size_t a, size_t b) {
    return std::max(starts[a].t, starts[b].t) <= std::min(ends[a].t, ends[b].t);
  };
  return JoinChains(std::move(tracks), WithoutSkips(pairs, n), config.ambiguity_ratio, overlapping);
}

}  // namespace cleanmap::perception

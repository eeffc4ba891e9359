#include "perception/tracking/track_duplicates.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

namespace cleanmap::perception {
namespace {

// Where `track` was at time t (linear between its points); nothing outside its life.
std::optional<Eigen::Vector2d> PositionAt(const FinishedTrack& track, double t) {
  const auto& pts = track.points;
  if (pts.empty() || t < pts.front().t || t > pts.back().t) return std::nullopt;
  const auto after = std::lower_bound(
      pts.begin(), pts.end(), t, [](const TrackPointEstimate& p, double v) { return p.t < v; });
  if (after == pts.begin()) return Eigen::Vector2d(after->x, after->y);
  const TrackPointEstimate& a = *(after - 1);
  const TrackPointEstimate& b = *after;
  const double f = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  return Eigen::Vector2d(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y));
}

// Whether at least min_share of `piece`'s points lie within radius of `other` at their time.
bool Shadows(const FinishedTrack& piece, const FinishedTrack& other, const DuplicateConfig& c) {
  if (piece.points.empty() || other.points.empty() || piece.points.back().t < other.points[0].t ||
      piece.points.front().t > other.points.back().t) {
    return false;
  }
  size_t near = 0;
  for (const TrackPointEstimate& p : piece.points) {
    const auto q = PositionAt(other, p.t);
    if (q && std::hypot(q->x() - p.x, q->y() - p.y) <= c.radius_m) ++near;
  }
  return static_cast<double>(near) >= c.min_share * static_cast<double>(piece.points.size());
}

}  // namespace

std::vector<FinishedTrack> DropDuplicateTracks(std::vector<FinishedTrack> tracks,
                                               const DuplicateConfig& config) {
  if (!config.enabled || tracks.size() < 2) return tracks;
  for (auto& t : tracks) {
    std::sort(t.points.begin(), t.points.end(),
              [](const TrackPointEstimate& a, const TrackPointEstimate& b) { return a.t < b.t; });
  }
  // Longest first, so a track is only ever measured against ones that are kept.
  std::vector<size_t> order(tracks.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return tracks[a].points.size() > tracks[b].points.size();
  });
  std::vector<bool> drop(tracks.size(), false);
  std::vector<size_t> kept;
  for (const size_t k : order) {
    drop[k] = std::any_of(kept.begin(), kept.end(), [&](size_t longer) {
      return Shadows(tracks[k], tracks[longer], config);
    });
    if (!drop[k]) kept.push_back(k);
  }
  std::vector<FinishedTrack> out;
  for (size_t k = 0; k < tracks.size(); ++k) {
    if (!drop[k]) out.push_back(std::move(tracks[k]));
  }
  return out;
}

}  // namespace cleanmap::perception

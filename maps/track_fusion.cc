#include "maps/track_fusion.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace cleanmap::maps {
namespace {

using Points = std::vector<TrackPoint>;  // one track

struct TrackRef {
  size_t robot = 0;
  const Points* points = nullptr;
};

// The track's position at t by linear interpolation, nullopt outside its span.
std::optional<TrackPoint> PositionAt(const Points& track, double t) {
  if (track.empty() || t < track.front().t || t > track.back().t) return std::nullopt;
  auto next = std::lower_bound(track.begin(), track.end(), t,
                               [](const TrackPoint& p, double time) { return p.t < time; });
  if (next->t == t || next == track.begin()) return *next;
  const TrackPoint& a = *(next - 1);
  const double f = (t - a.t) / (next->t - a.t);
  return TrackPoint{t, a.x + f * (next->x - a.x), a.y + f * (next->y - a.y)};
}

// The mean distance between a and b over the times of a's points within their overlap; nullopt
// when they overlap for less than min_overlap_s.
std::optional<double> MeanDistance(const Points& a, const Points& b,
                                   const TrackFusionConfig& config) {
  const double from = std::max(a.front().t, b.front().t), to = std::min(a.back().t, b.back().t);
  if (!(to - from >= config.min_overlap_s)) return std::nullopt;
  double sum = 0.0;
  int n = 0;
  for (const TrackPoint& p : a) {
    if (p.t < from || p.t > to) continue;
    const auto q = PositionAt(b, p.t);
    sum += std::hypot(p.x - q->x, p.y - q->y);
    ++n;
  }
  if (n == 0) return std::nullopt;
  return sum / n;
}

// One track from several: every member time, positions averaged where members overlap.
Points Fuse(const std::vector<const Points*>& members) {
  if (members.size() == 1) return *members[0];
  std::vector<double> times;
  for (const Points* m : members) {
    for (const TrackPoint& p : *m) times.push_back(p.t);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  Points fused;
  fused.reserve(times.size());
  for (const double t : times) {
    double x = 0.0, y = 0.0;
    int n = 0;
    for (const Points* m : members) {
      if (const auto p = PositionAt(*m, t)) {
        x += p->x;
        y += p->y;
        ++n;
      }
    }
    fused.push_back({t, x / n, y / n});
  }
  return fused;
}

// Whether two groups may be one person: no two of their tracks come from one robot at
// overlapping times (one tracker's tracks at the same time are different people).
bool Compatible(const std::vector<size_t>& a, const std::vector<size_t>& b,
                const std::vector<TrackRef>& tracks) {
  for (const size_t x : a) {
    for (const size_t y : b) {
      const TrackRef& p = tracks[x];
      const TrackRef& q = tracks[y];
      if (p.robot != q.robot) continue;
      if (p.points->front().t <= q.points->back().t && q.points->front().t <= p.points->back().t) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

std::vector<Points> FuseRobotTracks(const std::vector<std::vector<Points>>& per_robot,
                                    const TrackFusionConfig& config) {
  std::vector<TrackRef> tracks;
  for (size_t r = 0; r < per_robot.size(); ++r) {
    for (const Points& t : per_robot[r]) {
      if (!t.empty()) tracks.push_back({r, &t});
    }
  }
  // Candidate pairs of different robots, closest first: the best matches are joined first.
  std::vector<std::pair<double, std::pair<size_t, size_t>>> pairs;
  for (size_t a = 0; a < tracks.size(); ++a) {
    for (size_t b = a + 1; b < tracks.size(); ++b) {
      if (tracks[a].robot == tracks[b].robot) continue;
      const auto d = MeanDistance(*tracks[a].points, *tracks[b].points, config);
      if (d && *d <= config.max_distance_m) pairs.push_back({*d, {a, b}});
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<size_t> group_of(tracks.size());
  std::vector<std::vector<size_t>> groups(tracks.size());
  for (size_t k = 0; k < tracks.size(); ++k) {
    group_of[k] = k;
    groups[k] = {k};
  }
  for (const auto& [distance, pair] : pairs) {
    const size_t ga = group_of[pair.first], gb = group_of[pair.second];
    if (ga == gb || !Compatible(groups[ga], groups[gb], tracks)) continue;
    for (const size_t k : groups[gb]) group_of[k] = ga;
    groups[ga].insert(groups[ga].end(), groups[gb].begin(), groups[gb].end());
    groups[gb].clear();
  }
  std::vector<Points> out;
  for (const auto& members : groups) {
    if (members.empty()) continue;
    std::vector<const Points*> points;
    for (const size_t k : members) points.push_back(tracks[k].points);
    out.push_back(Fuse(points));
  }
  return out;
}

}  // namespace cleanmap::maps

#include "maps/track_fusion.h"

#include <algorithm>
#include <cmath>
#include <numeric>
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
                               [](const TrackPoint& p, double t) { return p.t < t; });
  if (next->t == t || next == track.begin()) return *next;
  const TrackPoint& a = *(next - 1);
  const double f = (t - a.t) / (next->t - a.t);
  return TrackPoint{t, a.x + f * (next->x - a.x), a.y + f * (next->y - a.y)};
}

// Whether a and b follow one person: their mean distance over the times of a's points within
// the overlap.
bool SamePerson(const Points& a, const Points& b, const TrackFusionConfig& config) {
  if (a.empty() || b.empty()) return false;
  const double from = std::max(a.front().t, b.front().t), to = std::min(a.back().t, b.back().t);
  if (!(to - from >= config.min_overlap_s)) return false;
  double sum = 0.0;
  int n = 0;
  for (const TrackPoint& p : a) {
    if (p.t < from || p.t > to) continue;
    const auto q = PositionAt(b, p.t);
    sum += std::hypot(p.x - q->x, p.y - q->y);
    ++n;
  }
  return n > 0 && sum / n <= config.max_distance_m;
}

size_t Find(std::vector<size_t>& parent, size_t k) {
  while (parent[k] != k) k = parent[k] = parent[parent[k]];
  return k;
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

}  // namespace

std::vector<Points> FuseRobotTracks(const std::vector<std::vector<Points>>& per_robot,
                                    const TrackFusionConfig& config) {
  std::vector<TrackRef> tracks;
  for (size_t r = 0; r < per_robot.size(); ++r) {
    for (const Points& t : per_robot[r]) tracks.push_back({r, &t});
  }
  std::vector<size_t> parent(tracks.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t a = 0; a < tracks.size(); ++a) {
    for (size_t b = a + 1; b < tracks.size(); ++b) {
      if (tracks[a].robot == tracks[b].robot) continue;  // one tracker's tracks are people apart
      if (SamePerson(*tracks[a].points, *tracks[b].points, config)) {
        parent[Find(parent, a)] = Find(parent, b);
      }
    }
  }
  std::vector<std::vector<const Points*>> groups(tracks.size());
  for (size_t k = 0; k < tracks.size(); ++k) groups[Find(parent, k)].push_back(tracks[k].points);
  std::vector<Points> out;
  for (const auto& members : groups) {
    if (!members.empty()) out.push_back(Fuse(members));
  }
  return out;
}

}  // namespace cleanmap::maps

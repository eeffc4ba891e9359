#include "perception/tracking/reidentification.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>
#include <tuple>
#include <utility>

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

namespace {

// Encounters of one person as one cluster of pieces, grown by average linkage: the two closest
// clusters that could be one person (never two places at once, every walk between them
// possible) are merged first, unless a rival (someone who cannot also be that person) looks
// nearly as close. Clusters, not pairs of an end and a start: a shopper met five times is five
// pieces in time order, and joining each end to the start that looks most alike skips the
// encounters in between and leaves them chained to one another, as several "people".
class PieceClusters {
 public:
  PieceClusters(const std::vector<FinishedTrack>& pieces, const std::vector<PieceAppearance>& looks,
                const ReidentificationConfig& config)
      : pieces_(pieces),
        looks_(looks),
        config_(config),
        members_(pieces.size()),
        near_(pieces.size()),
        version_(pieces.size(), 0) {
    for (size_t k = 0; k < pieces.size(); ++k) members_[k] = {k};
  }

  // Each cluster's pieces, in time order; clusters in order of their first piece.
  std::vector<std::vector<size_t>> Run() {
    for (size_t a = 0; a < pieces_.size(); ++a) {
      for (size_t b = a + 1; b < pieces_.size(); ++b) Consider(a, b);
    }
    while (!queue_.empty()) {
      const Candidate c = queue_.top();
      queue_.pop();
      if (version_[c.a] != c.version_a || version_[c.b] != c.version_b) continue;  // stale
      if (members_[c.a].empty() || members_[c.b].empty() || Ambiguous(c)) continue;
      Merge(c.a, c.b);
    }
    std::vector<std::vector<size_t>> clusters;
    for (auto& m : members_) {
      if (!m.empty()) clusters.push_back(std::move(m));
    }
    return clusters;
  }

 private:
  struct Candidate {
    double distance;
    size_t a, b;
    int version_a, version_b;
    bool operator<(const Candidate& o) const {  // the priority queue's top is the closest
      return std::tie(distance, a, b) > std::tie(o.distance, o.a, o.b);
    }
  };

  double Start(size_t piece) const { return pieces_[piece].points.front().t; }

  // Mean appearance distance over the clusters' pairs of pieces.
  double Distance(size_t a, size_t b) const {
    double sum = 0.0;
    for (size_t p : members_[a]) {
      for (size_t q : members_[b]) sum += AppearanceDistance(looks_[p], looks_[q], config_);
    }
    return sum / static_cast<double>(members_[a].size() * members_[b].size());
  }

  // Whether one person could have made both clusters' pieces: in time order, each piece starts
  // after the previous one ended, soon enough, and near enough for a walk.
  bool CouldBeOne(size_t a, size_t b) const {
    std::vector<size_t> all(members_[a]);
    all.insert(all.end(), members_[b].begin(), members_[b].end());
    std::sort(all.begin(), all.end(), [&](size_t x, size_t y) { return Start(x) < Start(y); });
    for (size_t k = 1; k < all.size(); ++k) {
      const TrackPointEstimate& end = pieces_[all[k - 1]].points.back();
      const TrackPointEstimate& start = pieces_[all[k]].points.front();
      const double gap = start.t - end.t;
      if (!(gap > 0.0) || gap > config_.max_gap_s) return false;
      if (std::hypot(start.x - end.x, start.y - end.y) > config_.max_speed * gap) return false;
    }
    return true;
  }

  // Records how alike two clusters look (for rivals), and queues them if they may merge.
  void Consider(size_t a, size_t b) {
    const double d = Distance(a, b);
    if (!(d <= config_.gate / config_.ambiguity_ratio)) return;
    near_[a][b] = d;
    near_[b][a] = d;
    if (d <= config_.gate && CouldBeOne(a, b)) {
      queue_.push(
          {d, std::min(a, b), std::max(a, b), version_[std::min(a, b)], version_[std::max(a, b)]});
    }
  }

  // Someone else looks nearly as much like one of the two and cannot also be the other.
  bool Ambiguous(const Candidate& c) const {
    const double rival_below = c.distance / config_.ambiguity_ratio;
    for (const auto& [self, other] : {std::pair{c.a, c.b}, std::pair{c.b, c.a}}) {
      for (const auto& [rival, d] : near_[self]) {
        if (rival != other && d < rival_below && !CouldBeOne(rival, other)) return true;
      }
    }
    return false;
  }

  void Merge(size_t a, size_t b) {
    members_[a].insert(members_[a].end(), members_[b].begin(), members_[b].end());
    std::sort(members_[a].begin(), members_[a].end(),
              [&](size_t x, size_t y) { return Start(x) < Start(y); });
    members_[b].clear();
    ++version_[a];
    ++version_[b];
    std::set<size_t> neighbours;
    for (size_t side : {a, b}) {
      for (const auto& [other, d] : near_[side]) {
        if (other != a && other != b) neighbours.insert(other);
        near_[other].erase(side);
      }
      near_[side].clear();
    }
    for (size_t other : neighbours) Consider(a, other);
  }

  const std::vector<FinishedTrack>& pieces_;
  const std::vector<PieceAppearance>& looks_;
  const ReidentificationConfig& config_;
  std::vector<std::vector<size_t>> members_;    // per cluster, indexed by its first piece's slot
  std::vector<std::map<size_t, double>> near_;  // clusters that look alike enough to be rivals
  std::vector<int> version_;                    // bumped when a cluster changes
  std::priority_queue<Candidate> queue_;
};

}  // namespace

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
  std::vector<FinishedTrack> people;
  for (const std::vector<size_t>& cluster : PieceClusters(sorted, sorted_looks, config).Run()) {
    FinishedTrack person{sorted[cluster.front()].id, {}};
    for (size_t piece : cluster) {
      auto& points = sorted[piece].points;
      person.points.insert(person.points.end(), points.begin(), points.end());
      person.id = std::min(person.id, sorted[piece].id);
    }
    people.push_back(std::move(person));
  }
  std::sort(people.begin(), people.end(),
            [](const FinishedTrack& a, const FinishedTrack& b) { return a.id < b.id; });
  return people;
}

}  // namespace cleanmap::perception

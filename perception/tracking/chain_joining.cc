#include "perception/tracking/chain_joining.h"

#include <algorithm>
#include <limits>
#include <tuple>
#include <utility>

namespace cleanmap::perception {
namespace {

// The cheapest candidate of `pieces` other than `self` that is a rival of `self`'s piece.
double CheapestRival(const std::vector<std::pair<double, size_t>>& pieces, size_t self,
                     const Rivals& rivals) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [cost, other] : pieces) {
    if (other != self && cost < best && (!rivals || rivals(self, other))) best = cost;
  }
  return best;
}

}  // namespace

std::vector<FinishedTrack> JoinChains(std::vector<FinishedTrack> tracks,
                                      std::vector<JoinCandidate> pairs, double ambiguity_ratio,
                                      const Rivals& rivals) {
  const size_t n = tracks.size();
  // Per piece, its candidates as an end (cost, the start) and as a start (cost, the end): in a
  // crowd a piece can often go on as two people, and then joining it to either is a guess.
  std::vector<std::vector<std::pair<double, size_t>>> starts_after(n), ends_before(n);
  for (const JoinCandidate& p : pairs) {
    starts_after[p.from].emplace_back(p.cost, p.to);
    ends_before[p.to].emplace_back(p.cost, p.from);
  }
  std::sort(pairs.begin(), pairs.end(), [](const JoinCandidate& a, const JoinCandidate& b) {
    return std::tie(a.cost, a.from, a.to) < std::tie(b.cost, b.from, b.to);
  });
  std::vector<int> next(n, -1), previous(n, -1);
  for (const JoinCandidate& p : pairs) {
    if (next[p.from] >= 0 || previous[p.to] >= 0) continue;
    const double rival = std::min(CheapestRival(starts_after[p.from], p.to, rivals),
                                  CheapestRival(ends_before[p.to], p.from, rivals));
    if (p.cost > ambiguity_ratio * rival) continue;
    next[p.from] = static_cast<int>(p.to);
    previous[p.to] = static_cast<int>(p.from);
  }
  std::vector<FinishedTrack> joined;
  for (size_t k = 0; k < n; ++k) {
    if (previous[k] >= 0) continue;  // not the first piece of its chain
    FinishedTrack chain{tracks[k].id, std::move(tracks[k].points)};
    for (int piece = next[k]; piece >= 0; piece = next[static_cast<size_t>(piece)]) {
      auto& more = tracks[static_cast<size_t>(piece)].points;
      chain.points.insert(chain.points.end(), more.begin(), more.end());
    }
    joined.push_back(std::move(chain));
  }
  return joined;
}

}  // namespace cleanmap::perception

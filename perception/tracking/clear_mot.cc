#include "perception/tracking/clear_mot.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

namespace cleanmap::perception {

double ClearMot::mota() const {
  return ground_truth > 0
             ? 1.0 - double(misses + false_positives + identity_switches) / ground_truth
             : 0.0;
}
double ClearMot::motp() const { return matches > 0 ? total_distance / matches : 0.0; }

ClearMot ScoreClearMot(const MotFrames& truth, const MotFrames& hypotheses, double threshold) {
  ClearMot score;
  std::map<int, int> current;     // truth id -> hypothesis id in the last frame it was matched
  std::map<int, int> last_match;  // truth id -> hypothesis id of its last match (for switches)
  std::set<double> times;
  for (const auto& [t, objects] : truth) times.insert(t);
  for (const auto& [t, objects] : hypotheses) times.insert(t);
  static const std::vector<MotObject> kNone;
  for (double t : times) {
    const auto ti = truth.find(t);
    const auto hi = hypotheses.find(t);
    const auto& gt = ti == truth.end() ? kNone : ti->second;
    const auto& hyp = hi == hypotheses.end() ? kNone : hi->second;
    ++score.frames;
    score.ground_truth += static_cast<int>(gt.size());
    auto distance = [&](size_t g, size_t h) {
      return std::hypot(gt[g].x - hyp[h].x, gt[g].y - hyp[h].y);
    };
    std::vector<int> gt_to(gt.size(), -1), hyp_to(hyp.size(), -1);
    // 1. Keep last frame's correspondences that are still valid.
    for (size_t g = 0; g < gt.size(); ++g) {
      const auto it = current.find(gt[g].id);
      if (it == current.end()) continue;
      for (size_t h = 0; h < hyp.size(); ++h) {
        if (hyp[h].id == it->second && hyp_to[h] < 0 && distance(g, h) <= threshold) {
          gt_to[g] = static_cast<int>(h);
          hyp_to[h] = static_cast<int>(g);
        }
      }
    }
    // 2. Match the rest, closest first.
    std::vector<std::tuple<double, size_t, size_t>> pairs;
    for (size_t g = 0; g < gt.size(); ++g) {
      if (gt_to[g] >= 0) continue;
      for (size_t h = 0; h < hyp.size(); ++h) {
        if (hyp_to[h] >= 0) continue;
        const double d = distance(g, h);
        if (d <= threshold) pairs.emplace_back(d, g, h);
      }
    }
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [d, g, h] : pairs) {
      if (gt_to[g] >= 0 || hyp_to[h] >= 0) continue;
      gt_to[g] = static_cast<int>(h);
      hyp_to[h] = static_cast<int>(g);
      const auto last = last_match.find(gt[g].id);
      if (last != last_match.end() && last->second != hyp[h].id) ++score.identity_switches;
    }
    current.clear();
    for (size_t g = 0; g < gt.size(); ++g) {
      if (gt_to[g] < 0) {
        ++score.misses;
        continue;
      }
      const size_t h = static_cast<size_t>(gt_to[g]);
      ++score.matches;
      score.total_distance += distance(g, h);
      current[gt[g].id] = hyp[h].id;
      last_match[gt[g].id] = hyp[h].id;
    }
    for (size_t h = 0; h < hyp.size(); ++h) score.false_positives += hyp_to[h] < 0;
  }
  return score;
}

}  // namespace cleanmap::perception

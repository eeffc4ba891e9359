#include "perception/tracking/identity_score.h"

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

namespace cleanmap::perception {

double IdentityScore::idf1() const {
  const int all = 2 * idtp + idfp + idfn;
  return all > 0 ? 2.0 * idtp / all : 1.0;
}
double IdentityScore::idp() const { return idtp + idfp > 0 ? double(idtp) / (idtp + idfp) : 1.0; }
double IdentityScore::idr() const { return idtp + idfn > 0 ? double(idtp) / (idtp + idfn) : 1.0; }

// Shortest augmenting paths with row and column potentials, one row at a time; column 0 of the
// internal arrays is the virtual start.
std::vector<int> MinCostAssignment(const std::vector<std::vector<double>>& cost) {
  const size_t n = cost.size();
  if (n == 0) return {};
  const size_t m = cost[0].size();
  if (m < n) throw std::invalid_argument("MinCostAssignment needs rows <= columns");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<size_t> row_of(m + 1, 0), previous(m + 1, 0);
  for (size_t row = 1; row <= n; ++row) {
    row_of[0] = row;
    size_t column = 0;
    std::vector<double> reach(m + 1, kInf);
    std::vector<bool> used(m + 1, false);
    do {
      used[column] = true;
      const size_t r = row_of[column];
      double delta = kInf;
      size_t next = 0;
      for (size_t c = 1; c <= m; ++c) {
        if (used[c]) continue;
        const double reduced = cost[r - 1][c - 1] - u[r] - v[c];
        if (reduced < reach[c]) reach[c] = reduced, previous[c] = column;
        if (reach[c] < delta) delta = reach[c], next = c;
      }
      for (size_t c = 0; c <= m; ++c) {
        if (used[c]) {
          u[row_of[c]] += delta;
          v[c] -= delta;
        } else {
          reach[c] -= delta;
        }
      }
      column = next;
    } while (row_of[column] != 0);
    do {
      const size_t before = previous[column];
      row_of[column] = row_of[before];
      column = before;
    } while (column != 0);
  }
  std::vector<int> assignment(n, -1);
  for (size_t c = 1; c <= m; ++c) {
    if (row_of[c] != 0) assignment[row_of[c] - 1] = static_cast<int>(c - 1);
  }
  return assignment;
}

IdentityScore ScoreIdentities(const MotFrames& truth, const MotFrames& hypotheses,
                              double threshold) {
  // Each side's trajectories by id, with their frame counts.
  auto count = [](const MotFrames& frames, std::map<int, size_t>* index, std::vector<int>* n) {
    for (const auto& [t, objects] : frames) {
      for (const MotObject& o : objects) {
        const auto [it, fresh] = index->try_emplace(o.id, n->size());
        if (fresh) n->push_back(0);
        ++(*n)[it->second];
      }
    }
  };
  std::map<int, size_t> truth_index, hypothesis_index;
  std::vector<int> truth_frames, hypothesis_frames;
  count(truth, &truth_index, &truth_frames);
  count(hypotheses, &hypothesis_index, &hypothesis_frames);
  std::map<std::pair<size_t, size_t>, int> together;  // frames a pair lies within the threshold
  for (const auto& [t, objects] : truth) {
    const auto h = hypotheses.find(t);
    if (h == hypotheses.end()) continue;
    for (const MotObject& o : objects) {
      for (const MotObject& q : h->second) {
        if (std::hypot(o.x - q.x, o.y - q.y) <= threshold) {
          ++together[{truth_index.at(o.id), hypothesis_index.at(q.id)}];
        }
      }
    }
  }
  // Maximising the covered frames is minimising their negative; a square matrix lets either side
  // stay unmatched (a zero column or row).
  const size_t size = std::max(truth_frames.size(), hypothesis_frames.size());
  std::vector<std::vector<double>> cost(size, std::vector<double>(size, 0.0));
  for (const auto& [pair, frames] : together) cost[pair.first][pair.second] = -frames;
  const std::vector<int> match = MinCostAssignment(cost);
  IdentityScore s;
  for (size_t a = 0; a < size; ++a) s.idtp += static_cast<int>(-cost[a][match[a]]);
  int all_truth = 0, all_hypotheses = 0;
  for (int f : truth_frames) all_truth += f;
  for (int f : hypothesis_frames) all_hypotheses += f;
  s.idfn = all_truth - s.idtp;
  s.idfp = all_hypotheses - s.idtp;
  return s;
}

}  // namespace cleanmap::perception

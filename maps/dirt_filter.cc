#include "maps/dirt_filter.h"

#include <algorithm>

namespace cleanmap::maps {
namespace {

double Median(std::vector<double>& values) {
  const size_t n = values.size();
  const size_t mid = n / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  if (n % 2 == 1) return values[mid];
  const double upper = values[mid];
  const double lower = *std::max_element(values.begin(), values.begin() + mid);
  return 0.5 * (lower + upper);
}

}  // namespace

std::vector<CellDirtState> MedianFilterDirt(const geometry::GridGeometry& geometry,
                                            std::vector<DirtObservation> observations) {
  struct Keyed {
    geometry::CellIndex cell;
    const DirtObservation* obs;
  };
  std::vector<Keyed> keyed;
  keyed.reserve(observations.size());
  for (const auto& o : observations) keyed.push_back({geometry.CellOf({o.x, o.y}), &o});
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return a.cell != b.cell ? a.cell < b.cell : a.obs->t < b.obs->t;
  });

  std::vector<CellDirtState> states;
  std::vector<double> scores;
  for (size_t begin = 0; begin < keyed.size();) {
    size_t end = begin;
    while (end < keyed.size() && keyed[end].cell == keyed[begin].cell) ++end;
    CellDirtState s;
    s.cell = keyed[begin].cell;
    s.observations = static_cast<int>(end - begin);
    scores.clear();
    for (size_t k = begin; k < end; ++k) {
      scores.push_back(keyed[k].obs->score);
      if (keyed[k].obs->dirty) ++s.dirty_observations;
    }
    s.dirty = 2 * s.dirty_observations > s.observations;
    s.median_score = Median(scores);
    s.median_t = keyed[begin + (end - begin - 1) / 2].obs->t;  // sorted by t within the cell
    states.push_back(s);
    begin = end;
  }
  return states;
}

}  // namespace cleanmap::maps

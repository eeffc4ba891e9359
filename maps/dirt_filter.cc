#include "maps/dirt_filter.h"

#include <algorithm>
#include <cstdint>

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

namespace {

// A frame that judged this many of a cell's pixels saw it well (a 0.2 m cell within about 1.5 m
// of the floor camera, at the projection's stride of 4): its vote counts in full. A glimpse
// counts in proportion; a nearer view does not count more, or its own mistakes (a grout joint
// at the image's edge) would outvote the frames that saw the cell well.
constexpr int kWellSeenSamples = 400;

struct Keyed {
  geometry::CellIndex cell;
  const DirtObservation* obs;
};

// One cell's observations [begin, end), sorted by time, pass by pass.
CellDirtState FilterCell(const std::vector<Keyed>& keyed, size_t begin, size_t end,
                         double pass_gap_s) {
  CellDirtState s;
  s.cell = keyed[begin].cell;
  s.observations = static_cast<int>(end - begin);
  std::vector<double> scores;
  bool found = false;
  for (size_t first = begin; first < end;) {
    size_t last = first + 1;
    while (last < end && keyed[last].obs->t - keyed[last - 1].obs->t <= pass_gap_s) ++last;
    int dirty = 0;
    int64_t dirty_votes = 0, votes = 0;
    scores.clear();
    for (size_t k = first; k < last; ++k) {
      scores.push_back(keyed[k].obs->score);
      dirty += keyed[k].obs->dirty;
      const int vote = std::min(keyed[k].obs->samples, kWellSeenSamples);
      votes += vote;
      dirty_votes += keyed[k].obs->dirty ? vote : 0;
    }
    s.dirty_observations += dirty;
    const bool pass_dirty = 2 * dirty_votes > votes;
    if (pass_dirty || !found) {
      s.median_score = Median(scores);
      s.median_t = keyed[first + (last - first - 1) / 2].obs->t;
    }
    found |= pass_dirty;
    first = last;
  }
  s.dirty = found;
  return s;
}

}  // namespace

std::vector<CellDirtState> MedianFilterDirt(const geometry::GridGeometry& geometry,
                                            std::vector<DirtObservation> observations,
                                            double pass_gap_s) {
  std::vector<Keyed> keyed;
  keyed.reserve(observations.size());
  for (const auto& o : observations) keyed.push_back({geometry.CellOf({o.x, o.y}), &o});
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return a.cell != b.cell ? a.cell < b.cell : a.obs->t < b.obs->t;
  });
  std::vector<CellDirtState> states;
  for (size_t begin = 0; begin < keyed.size();) {
    size_t end = begin;
    while (end < keyed.size() && keyed[end].cell == keyed[begin].cell) ++end;
    states.push_back(FilterCell(keyed, begin, end, pass_gap_s));
    begin = end;
  }
  return states;
}

}  // namespace cleanmap::maps

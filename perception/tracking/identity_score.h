// Identity scores of tracker output against ground truth (Ristani et al., 2016): every true
// trajectory is matched to at most one hypothesis trajectory, and back, so that the number of
// frames in which matched pairs lie within the threshold (IDTP) is as large as possible. Unlike
// MOTA, a track that follows the wrong person for a while, or a person cut into pieces, costs in
// proportion to the frames it gets wrong:
//   IDP = IDTP / hypothesis frames, IDR = IDTP / truth frames, IDF1 = 2 IDTP / (both).
#pragma once

#include <vector>

#include "perception/tracking/clear_mot.h"

namespace cleanmap::perception {

struct IdentityScore {
  int idtp = 0;  // frames of a true object covered by its matched hypothesis
  int idfn = 0;  // true object frames not so covered
  int idfp = 0;  // hypothesis frames not covering their matched object
  double idf1() const;
  double idp() const;
  double idr() const;
};

IdentityScore ScoreIdentities(const MotFrames& truth, const MotFrames& hypotheses,
                              double threshold = 0.5);

// The assignment of rows to columns that minimises the total cost (Hungarian method, O(n^2 m)
// for n <= m rows): column index per row. `cost` is rows x columns, rows <= columns.
std::vector<int> MinCostAssignment(const std::vector<std::vector<double>>& cost);

}  // namespace cleanmap::perception

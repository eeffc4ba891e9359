// Knowing a person again. A robot cleaning aisle by aisle meets the same shopper several times,
// minutes apart and out of sight in between, and each encounter is a new track: "people met"
// counts them all. Stitching (track_stitching.h) joins pieces seconds apart by where people
// walk; across minutes anyone could have walked anywhere, so what joins a later encounter to an
// earlier one is what the lidar shows of a person that does not change: how tall they are and
// how their clothes reflect the laser, on the legs and on the torso.
//
// A piece's appearance is the median over its detections. Pieces are gathered into people by
// average linkage: the two closest groups merge first, as long as one person could have made
// both (never in two places at once, every walk in between possible), they look alike within
// the gate, and no rival that cannot also be that person looks closer (or, with a cautious
// ambiguity ratio, nearly as close). So the five encounters of one shopper become one track in
// time order, and of two lookalikes seen at once the one who looks more like them is them.
#pragma once

#include <limits>
#include <span>
#include <vector>

#include "perception/tracking/people_tracker.h"

namespace cleanmap::perception {

// What one detection showed; NaN where it could not tell.
struct Look {
  double height = std::numeric_limits<double>::quiet_NaN();  // top above the floor, m
  double legs = std::numeric_limits<double>::quiet_NaN();    // median reflectivity, 0-100
  double torso = std::numeric_limits<double>::quiet_NaN();
};

// A piece's appearance: each field the median of the looks that had it; `looks` how many had the
// torso (the field every comparison needs).
struct PieceAppearance {
  Look median;
  int looks = 0;
};

struct ReidentificationConfig {
  bool enabled = true;
  double max_gap_s = 900.0;  // pieces farther apart in time are not compared
  double max_speed = 2.0;    // m/s: a later piece farther than this allows is someone else
  // How much one person's median varies from one encounter to the next (measured on simulated
  // missions: 1-5 reflectivity points on the torso, more on the legs, which trolleys and
  // suitcases reach into; the height with the rings the top falls between).
  double height_sigma_m = 0.08;
  double legs_sigma = 6.0;
  double torso_sigma = 4.0;
  int min_looks = 3;  // pieces with fewer looks at the torso are never joined
  double gate = 1.5;  // root-mean-square of the fields' differences in sigmas
  // Another way on this close (relative) makes a pair ambiguous. At 1 only a strictly closer
  // rival that cannot be the same person stops a join: on simulated crowds (supermarket seeds 3
  // and 7, airport 313) 0.5 left 1.24-2.1 tracks per person, 1 left 0.96-1.6, IDF1 about even.
  double ambiguity_ratio = 1.0;
};

PieceAppearance SummariseLooks(std::span<const Look> looks);

// Root-mean-square difference in sigmas over the fields both have (the torso must be among
// them); infinity when they cannot be compared.
double AppearanceDistance(const PieceAppearance& a, const PieceAppearance& b,
                          const ReidentificationConfig& config);

// `appearance[k]` belongs to `tracks[k]`. Returns one track per person, their pieces in time
// order under the first piece's id, in order of id.
std::vector<FinishedTrack> JoinReappearances(std::vector<FinishedTrack> tracks,
                                             std::span<const PieceAppearance> appearance,
                                             const ReidentificationConfig& config);

}  // namespace cleanmap::perception

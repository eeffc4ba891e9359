// People's legs in one frame of the forward RGB-D camera: the FLOBOT paper's Algorithm 1.
//   1. the floor (ground_plane.h), removed;
//   2. voxel-grid downsampling of what stands in the band where legs are;
//   3. Euclidean clusters there;
//   4. the candidate rules: the foot at most max_foot_height above the floor, an upright box
//      (taller than upright_ratio times its width), height, width and point-count limits; a
//      cluster as wide as two legs with a gap between them is split in two first;
//   5. a 64-bin colour histogram per candidate (4 levels per channel), and pairs of candidates
//      whose histograms' cosine similarity is at least min_pair_similarity and whose centres are
//      at most max_pair_distance apart, most similar first, each leg in one pair at most.
// Frames: points and results are in the camera's optical frame (x right, y down, z forward,
// metres); heights are above the fitted floor. PCL stays in the .cc.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "perception/rgbd/ground_plane.h"

namespace cleanmap::perception {

struct ColouredPoint {
  float x = 0, y = 0, z = 0;  // optical frame, metres; non-finite points are skipped
  uint8_t r = 0, g = 0, b = 0;
};

struct RgbdLegConfig {
  double voxel_size = 0.02;  // m, downsampling leaf
  GroundPlaneConfig floor;   // no floor, no legs
  double max_range = 10.0;   // m from the camera: farther points are left out
  // What is clustered, in m above the floor: above the floor's depth noise (which, 2-3 m away,
  // bridges the feet of one person and of neighbours) and below the thighs, where a person's
  // legs join (on PCL's five_people cloud, a band to 1 m made one cluster of every person).
  double band_min_height = 0.1;
  double band_max_height = 0.6;
  double cluster_tolerance = 0.03;  // m between neighbours of one cluster
  int min_cluster_points = 15;
  int max_cluster_points = 5000;
  double max_foot_height = 0.2;  // m: the cluster's lowest point above the floor
  double min_leg_height = 0.3;   // m, the cluster's vertical extent (at most the band's)
  double max_leg_height = 1.0;
  double max_leg_width = 0.3;  // m, the larger side of its footprint box
  // Two legs close together (or bridged by the depth camera's mixed pixels at their edges) make
  // one cluster: one wider than split_min_width and at most twice a leg's width is cut at the
  // emptiest strip of its footprint along its widest direction, when that strip (in the middle
  // half) holds at most split_gap_share of the average.
  double split_min_width = 0.2;  // m: a leg is narrower
  double split_bin = 0.02;       // m, strip width
  double split_gap_share = 0.3;
  double upright_ratio = 1.5;        // height over width at least
  double min_pair_similarity = 0.8;  // cosine of the colour histograms
  double max_pair_distance = 1.0;    // m between the two legs' centres
  double min_pair_distance = 0.08;   // m: closer, they are pieces of one thing (a post cut twice)
};

inline constexpr int kColourBins = 64;
using ColourHistogram = std::array<float, kColourBins>;

// The bin of a colour: 4 levels per channel (at 0, 85, 170 and 255), r major, the nearest level
// of each channel. Every colour has one, 0 (black) to 63 (white).
int ColourBin(uint8_t r, uint8_t g, uint8_t b);
// Adds one point's colour to a histogram, shared between the nearest two levels of each channel
// (weights summing to 1, all in bins 0..63): a leg in light and its twin in shade, whose colours
// straddle a level, still share their bins.
void AddColour(ColourHistogram& histogram, uint8_t r, uint8_t g, uint8_t b);
// The cosine similarity of two histograms; 0 if either is empty.
double HistogramSimilarity(const ColourHistogram& a, const ColourHistogram& b);

struct RgbdLeg {
  Eigen::Vector3d centre;  // of its points, optical frame
  double foot_height = 0;  // lowest point above the floor
  double height = 0;       // vertical extent
  double width = 0;        // larger side of the footprint box
  int points = 0;
  ColourHistogram histogram{};
};

struct LegPair {
  int first = 0, second = 0;  // indices into RgbdLegs::legs
  Eigen::Vector3d position;   // between the two legs, on the floor
  double similarity = 0;
};

struct RgbdLegs {
  std::optional<CameraFloor> floor;  // none: no legs either
  int clusters = 0;                  // in the band, before the candidate rules
  std::vector<RgbdLeg> legs;
  std::vector<LegPair> pairs;
};

RgbdLegs DetectRgbdLegs(std::span<const ColouredPoint> points, const RgbdLegConfig& config);

// Step 5 alone: the pairs among `legs`.
std::vector<LegPair> PairLegs(const std::vector<RgbdLeg>& legs, const CameraFloor& floor,
                              const RgbdLegConfig& config);

}  // namespace cleanmap::perception

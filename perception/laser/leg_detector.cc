#include "perception/laser/leg_detector.h"

#include <algorithm>
#include <tuple>

namespace cleanmap::perception {

LegDetector::LegDetector(LegClassifier classifier, LegDetectorConfig config)
    : classifier_(std::move(classifier)), config_(config) {}

LegDetector::LegDetector(LegDetectorConfig config)
    : LegDetector(LegClassifier::Load(config.model_path), config) {}

std::vector<LegCandidate> LegDetector::DetectLegs(const LaserScan& scan) const {
  const std::vector<ScanSegment> segments = SegmentScan(scan, config_.segmentation);
  std::vector<LegFeatures> features;
  features.reserve(segments.size());
  for (const auto& s : segments) features.push_back(ComputeLegFeatures(s));
  const std::vector<double> p = classifier_.Probabilities(features);
  std::vector<LegCandidate> legs;
  for (size_t k = 0; k < segments.size(); ++k) {
    if (p[k] >= config_.leg_threshold) legs.push_back({segments[k].centroid, p[k]});
  }
  return legs;
}

std::vector<LegPerson> LegDetector::DetectPeople(const LaserScan& scan) const {
  const std::vector<LegCandidate> legs = DetectLegs(scan);
  // Greedy pairing, closest pairs first: cheap and, with legs of different people rarely
  // closer than a person's own two, what an exhaustive assignment would give.
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t a = 0; a < legs.size(); ++a) {
    for (size_t b = a + 1; b < legs.size(); ++b) {
      const double d = (legs[a].position - legs[b].position).norm();
      if (d <= config_.max_pair_distance_m) pairs.emplace_back(d, a, b);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> used(legs.size(), false);
  std::vector<LegPerson> people;
  for (const auto& [d, a, b] : pairs) {
    if (used[a] || used[b]) continue;
    used[a] = used[b] = true;
    people.push_back({(legs[a].position + legs[b].position) / 2,
                      std::max(legs[a].probability, legs[b].probability), 2});
  }
  for (size_t k = 0; k < legs.size(); ++k) {
    if (!used[k] && legs[k].probability >= config_.single_leg_threshold) {
      people.push_back({legs[k].position, legs[k].probability, 1});
    }
  }
  return people;
}

}  // namespace cleanmap::perception

// The labelled leg_tracker scans of ../shared/data/laser2d/leg_tracker (its README gives the CSV
// format): the bag and the CSV of the same 197 scans, for the bag reader's and replay's tests.
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "recordings/bag_recording.h"

namespace cleanmap::testing {

inline constexpr const char* kLegBag =
    "../shared/data/laser2d/leg_tracker/positive_1_extracted.bag";
inline constexpr const char* kLegCsv =
    "../shared/data/laser2d/leg_tracker/positive_1_extracted.csv";

// One scan's row: its stamp and geometry, the legs labelled in it (laser frame) and its ranges.
struct CsvScan {
  double t = 0, angle_min = 0, angle_increment = 0;
  std::vector<std::pair<double, double>> legs;
  std::vector<std::string> ranges;  // as printed: 4 decimals, inf and nan kept
};

inline std::vector<CsvScan> ReadLegCsv() {
  std::ifstream in(kLegCsv);
  std::vector<CsvScan> scans;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    CsvScan s;
    s.t = std::stod(f[0]) + std::stod(f[1]) * 1e-9;
    s.angle_min = std::stod(f[3]);
    s.angle_increment = std::stod(f[5]);
    const size_t legs = std::stoul(f[10]);
    for (size_t k = 0; k < legs; ++k) {
      s.legs.push_back({std::stod(f[11 + 2 * k]), std::stod(f[12 + 2 * k])});
    }
    const size_t n = std::stoul(f[11 + 2 * legs]);
    s.ranges.assign(f.begin() + static_cast<long>(12 + 2 * legs),
                    f.begin() + static_cast<long>(12 + 2 * legs + n));
    scans.push_back(std::move(s));
  }
  return scans;
}

// How to read the bag: its scans are on /training_scan, and it has no tf (a fixed laser).
inline recordings::BagOptions LegTrackerOptions() {
  recordings::BagOptions options;
  options.topics.laser = {"/training_scan"};
  options.site_id = "lab";
  return options;
}

}  // namespace cleanmap::testing

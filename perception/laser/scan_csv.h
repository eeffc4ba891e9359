// Laser scans as CSV, one scan per row (the layout of leg_tracker's scans converted from ROS
// bags, also used for `scan2d.csv` in mission logs): `#` comment lines, then
//   stamp_sec, stamp_nsec, frame_id, angle_min, angle_max, angle_increment, time_increment,
//   scan_time, range_min, range_max, [n_legs, leg_x0, leg_y0, ...,] n_ranges, r0 ... r(n-1)
// The bracketed leg positions (scan frame, metres) appear in labelled files only. Ranges may be
// `inf` or `nan` (no return).
#pragma once

#include <istream>
#include <string>
#include <vector>

#include "perception/laser/laser_scan.h"

namespace cleanmap::perception {

struct LabelledScan {
  LaserScan scan;
  std::vector<Eigen::Vector2d> legs;  // empty for unlabelled files
};

// InvalidInput naming the line for a malformed row: a count that disagrees with the row's
// length, a non-number, an angle increment that is not positive, more than 100,000 beams.
std::vector<LabelledScan> ReadScanCsv(std::istream& in, bool labelled);
std::vector<LabelledScan> ReadScanCsvFile(const std::string& path, bool labelled);

// One unlabelled row (no trailing newline), readable by ReadScanCsv.
std::string FormatScanCsvRow(const LaserScan& scan, const std::string& frame_id);

}  // namespace cleanmap::perception

// A planar laser scan (a 2D laser at leg height, e.g. 0.15 m above the floor on the scrubber):
// beam k points at angle_min + k * angle_increment in the laser frame (x forward, y left,
// angles counter-clockwise from x). Ranges outside [range_min, range_max] or not finite are no
// return.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace cleanmap::perception {

struct LaserScan {
  double t = 0.0;  // UTC seconds
  double angle_min = 0.0, angle_increment = 0.0;
  double range_min = 0.0, range_max = 0.0;
  std::vector<float> ranges;

  bool Valid(size_t k) const {
    const double r = ranges[k];
    return std::isfinite(r) && r >= range_min && r <= range_max;
  }
  double Angle(size_t k) const { return angle_min + static_cast<double>(k) * angle_increment; }
  Eigen::Vector2d Point(size_t k) const {
    const double a = Angle(k);
    return {ranges[k] * std::cos(a), ranges[k] * std::sin(a)};
  }
};

}  // namespace cleanmap::perception

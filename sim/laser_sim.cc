#include "sim/laser_sim.h"

#include <limits>
#include <random>

#include "sim/ray_cast.h"

namespace cleanmap::sim {

perception::LaserScan RenderScan2d(const World& world, const Eigen::Isometry3d& map_from_laser,
                                   const Scan2dConfig& config, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, config.range_noise_m);
  const Eigen::Vector3d origin = map_from_laser.translation();
  const double height = origin.z();
  // Only boxes that cross the scan plane and lie within range.
  std::vector<const WorldBox*> boxes;
  for (const WorldBox& b : world.boxes) {
    if (b.min.z() > height || b.max.z() < height) continue;
    const Eigen::Vector3d nearest = origin.cwiseMax(b.min).cwiseMin(b.max);
    if ((nearest - origin).norm() <= config.range_max) boxes.push_back(&b);
  }
  perception::LaserScan scan;
  scan.angle_min = config.angle_min;
  scan.angle_increment = config.angle_increment;
  scan.range_min = config.range_min;
  scan.range_max = config.range_max;
  scan.ranges.reserve(static_cast<size_t>(config.beams));
  for (int k = 0; k < config.beams; ++k) {
    const double a = config.angle_min + k * config.angle_increment;
    const Eigen::Vector3d d =
        map_from_laser.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    double best = std::numeric_limits<double>::infinity();
    for (const WorldBox* b : boxes) {
      if (const auto t = RayBox(origin, d, *b); t && *t < best) best = *t;
    }
    for (const WorldPerson& p : world.people) {
      if (const auto t = RayPerson(origin, d, p); t && *t < best) best = *t;
    }
    // No return beyond the maximum range, as a real scanner reports it.
    scan.ranges.push_back(best <= config.range_max ? static_cast<float>(best + noise(rng))
                                                   : std::numeric_limits<float>::infinity());
  }
  return scan;
}

}  // namespace cleanmap::sim

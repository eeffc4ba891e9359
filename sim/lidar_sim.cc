#include "sim/lidar_sim.h"

#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "sim/ray_cast.h"

namespace cleanmap::sim {

perception::LidarCloud RenderVlp16(const World& world, const Eigen::Isometry3d& map_from_sensor,
                                   const Vlp16Config& config, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, config.range_noise_m);
  std::uniform_real_distribution<double> jitter(-5.0, 5.0);
  std::normal_distribution<double> unit_noise(0.0, 1.0);
  const Eigen::Vector3d origin = map_from_sensor.translation();
  const Eigen::Matrix3d rotation = map_from_sensor.linear();
  // Only what can be hit: boxes and people within range of the sensor.
  std::vector<const WorldBox*> boxes;
  for (const WorldBox& b : world.boxes) {
    const Eigen::Vector3d nearest = origin.cwiseMax(b.min).cwiseMin(b.max);
    if ((nearest - origin).norm() < config.max_range_m) boxes.push_back(&b);
  }
  // A level sensor's beams of one firing share their horizontal direction, so the people they
  // might hit are found once per firing.
  const bool level = std::abs(rotation(2, 0)) < 1e-9 && std::abs(rotation(2, 1)) < 1e-9;
  std::vector<const WorldPerson*> people;
  perception::LidarCloud cloud;
  const int firings = static_cast<int>(std::lround(360.0 / config.azimuth_step_deg));
  cloud.reserve(static_cast<size_t>(firings) * 16);
  for (int f = 0; f < firings; ++f) {
    const double azimuth = f * config.azimuth_step_deg * M_PI / 180.0;
    people.clear();
    const Eigen::Vector3d horizontal =
        rotation * Eigen::Vector3d(std::cos(azimuth), std::sin(azimuth), 0);
    for (const WorldPerson& p : world.people) {
      if (!level || RayMayHitPerson(origin, horizontal, p)) people.push_back(&p);
    }
    for (int beam = 0; beam < 16; ++beam) {
      const double elevation = (-15.0 + 2.0 * beam) * M_PI / 180.0;
      const Eigen::Vector3d local(std::cos(elevation) * std::cos(azimuth),
                                  std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      const Eigen::Vector3d d = rotation * local;
      double best = std::numeric_limits<double>::max();
      double intensity = 0.0;
      bool person = false;
      if (d.z() < -1e-9) {  // the floor
        best = -origin.z() / d.z();
        intensity = 8.0;
      }
      for (const WorldBox* b : boxes) {
        if (const auto t = RayBox(origin, d, *b); t && *t < best) {
          best = *t;
          intensity = b->intensity;
        }
      }
      for (const WorldPerson* p : people) {
        float part = 0.0f;
        if (const auto t = RayPerson(origin, d, *p, &part); t && *t < best) {
          best = *t;
          intensity = part;
          person = true;
        }
      }
      if (best > config.max_range_m) continue;
      const Eigen::Vector3d p = local * (best + noise(rng));
      // Cloth is not a calibrated target: its returns scatter around its reflectivity.
      const double returned = person ? intensity * (1.0 + 0.15 * unit_noise(rng)) + unit_noise(rng)
                                     : intensity + jitter(rng);
      cloud.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()),
                       static_cast<float>(p.z()), static_cast<float>(std::max(0.0, returned))});
    }
  }
  return cloud;
}

}  // namespace cleanmap::sim

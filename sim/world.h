// The simulated world, in the map frame (metres, z up, floor at z = 0): axis-aligned boxes for
// walls, shelves, counters and racks; people as vertical cylinders at a given time.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace cleanmap::sim {

struct WorldBox {
  Eigen::Vector3d min, max;
  float intensity = 70.0f;  // lidar return intensity of the material
  bool wall = false;        // walls and fixed structure (the static map's truth)
};

struct WorldPerson {
  int id = 0;
  double x = 0, y = 0;
  double radius = 0.25, height = 1.75;
};

struct World {
  std::vector<WorldBox> boxes;
  std::vector<WorldPerson> people;
};

}  // namespace cleanmap::sim

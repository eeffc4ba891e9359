// The site's fixed structure taken out of a lidar frame before clustering. Someone standing at a
// shelf end, in line with its face, or a hand's breadth from a long shelf seen at a slant, is
// glued to it by the rings' tolerance, and no cut from above or along the face parts them: to the
// detector they are one shelf-sized cluster, and rejected. A robot that cleans a site every day
// knows where its shelves are (the static map's structure columns, maps::StructureGrid): with
// their returns gone the person stands alone. The caller says what is structure, by map-frame
// position, so this library needs no map.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "perception/lidar/lidar_types.h"

namespace cleanmap::perception {

// Whether a return at (x, y), map frame, is on the site's fixed structure.
using IsStructure = std::function<bool(double x, double y)>;

// `cloud` (sensor frame) without the returns whose map-frame position `is_structure` names.
LidarCloud WithoutStructure(const LidarCloud& cloud, const Eigen::Isometry3d& map_from_sensor,
                            const IsStructure& is_structure);

// Every 4th return of `cloud`, in the map frame: what the site's static map (and so its
// structure) is built from. Its 10 cm voxels are still hit, at a quarter of the rays.
std::vector<Eigen::Vector3f> StaticMapPoints(const LidarCloud& cloud,
                                             const Eigen::Isometry3d& map_from_sensor);

}  // namespace cleanmap::perception

// Ray-casting primitives of the simulator's sensors: rays from o along d (not necessarily unit
// length), the hit parameter t > 0 of the first surface, if any.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "sim/world.h"

namespace cleanmap::sim {

std::optional<double> RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                             const WorldBox& box);
// A vertical cylinder of radius r around (cx, cy) between heights z0 and z1.
std::optional<double> RayVerticalCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                          double cx, double cy, double r, double z0, double z1);
// The same cylinder, solid: its caps are hit too (where the ray is both within the radius and
// between the heights).
std::optional<double> RaySolidVerticalCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                               double cx, double cy, double r, double z0,
                                               double z1);
// A vertical cylinder of elliptical section around (cx, cy): semi-axes `along` the heading (rad)
// and `across` it.
std::optional<double> RayVerticalEllipticCylinder(const Eigen::Vector3d& o,
                                                  const Eigen::Vector3d& d, double cx, double cy,
                                                  double heading, double along, double across,
                                                  double z0, double z1);
// False if the ray's ground projection passes outside the vertical cylinder that holds all of
// the person: then it cannot hit them (cheap; rays with the same horizontal direction share it).
bool RayMayHitPerson(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const WorldPerson& p);
// A person: one cylinder, torso and two legs, or a body (world.h). Its parts are open tubes: a
// ray from below can pass up through the bottom of the head. The VLP-16 at 0.8 m has few beams
// that do, and its tests were measured so; the forward camera, looking up at every head from
// 0.55 m, closes the head with PersonHead. `reflectivity`, if given,
// receives that of the part that was hit.
std::optional<double> RayPerson(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                const WorldPerson& p, float* reflectivity = nullptr);
// A body's head as a solid cylinder, chin to crown (none for the other kinds of person).
std::optional<double> RayPersonHead(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                    const WorldPerson& p);

}  // namespace cleanmap::sim

// Where things are, in the map frame (docs/conventions.md): one vocabulary for the whole tree.
//
//   Position      a point on the floor, metres                        (zones, cell centres)
//   Pose2D        a planar robot pose: position and heading           (what a sensor frame is
//                                                                      projected with)
//   StampedPose   a Pose2D at a UTC time                              (a trajectory sample, as
//                                                                      stored per mission)
//
// A trajectory is a time-sorted span of StampedPoses; PoseAt interpolates it.
#pragma once

#include <span>

namespace cleanmap::geometry {

struct Position {
  double x = 0.0;  // metres, map frame
  double y = 0.0;
  bool operator==(const Position&) const = default;
};

struct Pose2D {
  double x = 0.0;  // metres, map frame
  double y = 0.0;
  double yaw = 0.0;  // radians, counter-clockwise from map +x
  Position position() const { return {x, y}; }
};

// Flat rather than {t, Pose2D}: it is the stored record (mapstore/record_blob.h packs t, x, y,
// yaw) and the wire format's field names.
struct StampedPose {
  double t = 0.0;  // UTC seconds
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  static StampedPose At(double t, const Pose2D& pose) { return {t, pose.x, pose.y, pose.yaw}; }
  Pose2D pose() const { return {x, y, yaw}; }
};

// Wraps an angle to (-pi, pi].
double WrapAngle(double radians);

// Pose at time t between two timestamped poses (linear in position, shortest way in yaw).
Pose2D InterpolatePose(const Pose2D& a, double ta, const Pose2D& b, double tb, double t);

// The pose of a time-sorted trajectory at time t: interpolated between its neighbours, held at
// the first or last sample outside its span. The trajectory must not be empty.
Pose2D PoseAt(std::span<const StampedPose> trajectory, double t);

}  // namespace cleanmap::geometry

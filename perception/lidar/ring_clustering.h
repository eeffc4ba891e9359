// Adaptive Euclidean clustering in nested rings around the sensor (the FLOBOT/IROS'17 scheme):
// points are split into rings by their 3D distance to the sensor, and each ring is clustered with
// its own tolerance, growing with range as the beams spread apart. Within a ring two points belong
// to one cluster when a chain of points links them with steps shorter than the tolerance: exactly
// the connected components PCL's EuclideanClusterExtraction finds, but computed with a hash grid
// of tolerance-sized cells and union-find instead of a kd-tree radius search per point.
#pragma once

#include <vector>

#include "perception/lidar/lidar_types.h"

namespace cleanmap::perception {

struct RingClusteringConfig {
  float z_min = -0.8f;  // pass-through on z in the sensor frame, metres
  float z_max = 2.0f;
  // Ring widths from the sensor outwards, metres (sum: the detection range).
  std::vector<float> ring_widths = {2, 3, 3, 3, 3, 3, 3, 2, 3, 3, 3, 3, 3, 3};
  float tolerance_step = 0.1f;  // ring i (from 0) uses tolerance (i + 1) * tolerance_step, metres
  int min_cluster_points = 5;   // clusters outside [min, max] points are dropped
  int max_cluster_points = 30000;
  // The reference clusters each ring on its own, so a person standing on a ring boundary becomes
  // two clusters, each too small or too short for the volume filter. Joined, two clusters of
  // neighbouring rings are one when points of theirs are closer than the outer ring's tolerance
  // (and the size limits apply to the joined cluster).
  bool join_across_rings = true;
};

// Clusters of the points `points` of the cloud, ring by ring (inner rings first), each a list of
// point indices. The points' z is not looked at: the caller removed the ground.
std::vector<ClusterIndices> ClusterInRings(const LidarCloud& cloud, const ClusterIndices& points,
                                           const RingClusteringConfig& config);
// The same over the points with z in [z_min, z_max] (the reference's pass-through).
std::vector<ClusterIndices> ClusterInRings(const LidarCloud& cloud,
                                           const RingClusteringConfig& config);

// One Euclidean clustering of `indices` with one tolerance (the kernel of the above).
std::vector<ClusterIndices> EuclideanClusters(const LidarCloud& cloud,
                                              const ClusterIndices& indices, float tolerance,
                                              int min_points, int max_points);

}  // namespace cleanmap::perception

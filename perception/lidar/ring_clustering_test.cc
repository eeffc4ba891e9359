#include "perception/lidar/ring_clustering.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "perception/lidar/cloud_io.h"
#include "perception/lidar/human_detector.h"
#include "tests/testing/pcl_reference_clustering.h"
#include "tests/testing/vlp16_scene.h"

namespace cleanmap::perception {
namespace {

using ClusterSet = std::set<std::vector<int>>;

ClusterSet Canonical(std::vector<ClusterIndices> clusters) {
  ClusterSet out;
  for (auto& c : clusters) {
    std::sort(c.begin(), c.end());
    out.insert(c);
  }
  return out;
}

TEST(RingClusteringTest, SameClustersAsPclOnTheRealScan) {
  const LidarCloud scan = ReadCloudFile("../shared/data/pointclouds/fast_gicp/251370668.pcd");
  // Ring 2 of the reference scheme (5-8 m, tolerance 0.3 m), and a slab near the sensor.
  for (const auto& [inner, outer, tolerance] :
       {std::tuple{5.0f, 8.0f, 0.3f}, std::tuple{0.0f, 5.0f, 0.2f},
        std::tuple{8.0f, 20.0f, 0.5f}}) {
    ClusterIndices ring;
    for (size_t k = 0; k < scan.size(); ++k) {
      const auto& p = scan[k];
      const float d = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      if (d > inner && d <= outer && p.z >= -0.8f && p.z <= 2.0f) ring.push_back(int(k));
    }
    ASSERT_GT(ring.size(), 1000u);
    const ClusterSet ours = Canonical(EuclideanClusters(scan, ring, tolerance, 5, 30000));
    const ClusterSet reference =
        Canonical(testing::PclEuclideanClusters(testing::ToPcl(scan), ring, tolerance, 5, 30000));
    EXPECT_GT(ours.size(), 3u);
    EXPECT_EQ(ours, reference) << "ring " << inner << "-" << outer << " m";
  }
}

TEST(RingClusteringTest, EveryGeneratedPersonIsOneClusterThatPassesTheVolumeFilter) {
  const testing::SceneConfig scene = testing::SupermarketScene();
  const LidarCloud cloud = testing::RenderVlp16(scene);
  EXPECT_GT(cloud.size(), 27000u);
  const auto clusters = ClusterInRings(
      cloud, PointsAboveGround(cloud, scene.sensor_height, -0.8f, 2.0f, GroundConfig{}),
      RingClusteringConfig{});
  const VolumeFilterConfig volume;
  std::vector<int> hits(scene.people.size(), 0);
  int passing = 0;
  for (const auto& c : clusters) {
    const Box3 box = BoundingBox(cloud, c);
    if (!PassesVolumeFilter(cloud, c, box, volume)) continue;
    ++passing;
    const Eigen::Vector3f centre = Centroid(cloud, c);
    for (size_t k = 0; k < scene.people.size(); ++k) {
      if (std::hypot(centre.x() - scene.people[k].x, centre.y() - scene.people[k].y) < 0.4f) {
        ++hits[k];
      }
    }
  }
  for (size_t k = 0; k < scene.people.size(); ++k) {
    EXPECT_EQ(hits[k], 1) << "person " << k << " at (" << scene.people[k].x << ", "
                          << scene.people[k].y << ")";
  }
  // Shelves and walls are far too large to pass; the trolley (0.9 x 0.6 x 1.0 m) is person-sized.
  EXPECT_LE(passing, static_cast<int>(scene.people.size()) + 2);
}

// People all round the sensor, 2.5-9 m away, seen as thin as a person is deep when they stand on
// an axis: the reference box (sensor x and y extents both >= 0.2 m) loses exactly those, the
// cluster-axes one keeps every bearing.
TEST(RingClusteringTest, TheVolumeFilterKeepsPeopleAtEveryBearing) {
  testing::SceneConfig scene;
  scene.sensor_height = 1.2f;  // high enough for the z pass-through to clear the floor
  scene.hall_half_x = scene.hall_half_y = 14.0f;
  for (int k = 0; k < 16; ++k) {
    const float bearing = static_cast<float>(k) * static_cast<float>(M_PI) / 8.0f;
    const float range = 2.5f + 0.4f * static_cast<float>(k);
    scene.people.push_back({range * std::cos(bearing), range * std::sin(bearing), 0.15f, 1.7f});
  }
  const LidarCloud cloud = testing::RenderVlp16(scene);
  const auto clusters = ClusterInRings(cloud, RingClusteringConfig{});
  auto people_passing = [&](VolumeFrame frame) {
    VolumeFilterConfig volume;
    volume.frame = frame;
    std::set<size_t> found;
    for (const auto& c : clusters) {
      if (!PassesVolumeFilter(cloud, c, BoundingBox(cloud, c), volume)) continue;
      const Eigen::Vector3f centre = Centroid(cloud, c);
      for (size_t k = 0; k < scene.people.size(); ++k) {
        if (std::hypot(centre.x() - scene.people[k].x, centre.y() - scene.people[k].y) < 0.4f) {
          found.insert(k);
        }
      }
    }
    return found;
  };
  const auto bearing_invariant = people_passing(VolumeFrame::kClusterAxes);
  const auto reference = people_passing(VolumeFrame::kSensorAxes);
  EXPECT_EQ(bearing_invariant.size(), scene.people.size());
  // Bearings 0, 90, 180 and 270 degrees (k = 0, 4, 8, 12) show 0.18 m of depth along an axis.
  for (size_t k : {0u, 4u, 8u, 12u}) EXPECT_EQ(reference.count(k), 0u) << "person " << k;
  EXPECT_GE(reference.size(), 6u);  // most of the twelve others pass either way
}

TEST(RingClusteringTest, RingsUseGrowingTolerances) {
  // Two points 0.25 m apart: apart at 1 m (tolerance 0.1), together at 3 m (tolerance 0.2)...
  // each with 5 neighbours so the clusters are big enough.
  LidarCloud cloud;
  for (float range : {1.0f, 3.5f}) {
    for (int k = 0; k < 6; ++k) cloud.push_back({range, 0.02f * float(k), 0.0f, 1.0f});
    for (int k = 0; k < 6; ++k) cloud.push_back({range, 0.02f * float(k) + 0.35f, 0.0f, 1.0f});
  }
  const auto clusters = ClusterInRings(cloud, RingClusteringConfig{});
  // Ring 0 (tolerance 0.1): two clusters; ring 1 (tolerance 0.2): 0.25 m gap still splits.
  EXPECT_EQ(clusters.size(), 4u);
  RingClusteringConfig wide;
  wide.tolerance_step = 0.3f;  // ring 0: 0.3, ring 1: 0.6 -> the gaps close
  EXPECT_EQ(ClusterInRings(cloud, wide).size(), 2u);
}

}  // namespace
}  // namespace cleanmap::perception

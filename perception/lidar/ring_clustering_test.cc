#include "perception/lidar/ring_clustering.h"

#include <gtest/gtest.h>

#include <algorithm>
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
  const auto clusters = ClusterInRings(cloud, RingClusteringConfig{});
  const VolumeFilterConfig volume;
  std::vector<int> hits(scene.people.size(), 0);
  int passing = 0;
  for (const auto& c : clusters) {
    const Box3 box = BoundingBox(cloud, c);
    if (!PassesVolumeFilter(box, volume)) continue;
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

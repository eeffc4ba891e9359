#include "perception/lidar/cluster_features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>

#include "perception/lidar/cloud_io.h"

namespace cleanmap::perception {
namespace {

ClusterIndices All(const LidarCloud& cloud) {
  ClusterIndices all(cloud.size());
  std::iota(all.begin(), all.end(), 0);
  return all;
}

// The real KITTI pedestrian, moved back from its box frame to the lidar frame (the box's
// bottom centre is at (8.73, -1.856, -1.600) m in lidar coordinates).
LidarCloud KittiPedestrian() {
  LidarCloud cloud = ReadCloudFile("../shared/data/pointclouds/kitti/000000_Pedestrian_0.bin");
  for (auto& p : cloud) {
    p.x += 8.73f;
    p.y += -1.856f;
    p.z += -1.600f;
  }
  return cloud;
}

std::vector<std::pair<double, double>> RangeFile(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  std::vector<std::pair<double, double>> ranges;
  int index;
  double lo, hi;
  while (in >> index >> lo >> hi) ranges.push_back({lo, hi});
  return ranges;
}

TEST(ClusterFeaturesTest, HandComputedSmallCluster) {
  // Four points in two slices; intensities 0, 10, 20, 30.
  const LidarCloud cloud = {{1, 0, 0, 0}, {1, 0.5f, 0, 10}, {2, 0, 1, 20}, {2, 0.25f, 1, 30}};
  const auto f = ComputeClusterFeatures(cloud, All(cloud), FeatureLayout::kFlobot71);
  ASSERT_EQ(f.size(), 71u);
  EXPECT_EQ(f[0], 4.0);
  EXPECT_DOUBLE_EQ(f[1], 1.0);  // min of x^2 + y^2 + z^2, not its square root
  // Slices: height 1 m in 10 slices; z = 0 goes to slice 0, z = 1 to slice 9 (clamped).
  EXPECT_DOUBLE_EQ(f[14], 0.0);                    // slice 0 x-extent
  EXPECT_DOUBLE_EQ(f[15], 0.5);                    // slice 0 y-extent
  EXPECT_DOUBLE_EQ(f[32], 0.0);                    // slice 9 x-extent
  EXPECT_DOUBLE_EQ(f[33], 0.25);                   // slice 9 y-extent
  EXPECT_DOUBLE_EQ(f[16], 0.0);                    // empty slice 1
  EXPECT_NEAR(f[34], 1.0 + 0.0625, 1e-6);          // slice 0 centroid (1, 0.25, 0)
  EXPECT_NEAR(f[43], 4.0 + 0.015625 + 1.0, 1e-6);  // slice 9 centroid (2, 0.125, 1)
  // Intensity: 25 bins of width 1.2 between 0 and 30: 0 -> bin 0, 10 -> 8, 20 -> 16, 30 -> 24.
  EXPECT_EQ(f[44], 1.0);
  EXPECT_EQ(f[44 + 8], 1.0);
  EXPECT_EQ(f[44 + 16], 1.0);
  EXPECT_EQ(f[44 + 24], 1.0);
  EXPECT_NEAR(f[69], std::sqrt(125.0), 1e-9);  // population standard deviation
  EXPECT_DOUBLE_EQ(f[70], 15.0);
  // The 61-value layout drops the ten centroid norms and keeps the rest in order.
  const auto g = ComputeClusterFeatures(cloud, All(cloud), FeatureLayout::kOnline61);
  ASSERT_EQ(g.size(), 61u);
  EXPECT_EQ(std::vector<double>(g.begin(), g.begin() + 34),
            std::vector<double>(f.begin(), f.begin() + 34));
  EXPECT_EQ(std::vector<double>(g.begin() + 34, g.end()),
            std::vector<double>(f.begin() + 44, f.end()));
}

TEST(ClusterFeaturesTest, DegenerateClustersFollowTheReference) {
  // Flat (zero height) and single-intensity: 30 zero slice values; every point in bin 25.
  const LidarCloud flat = {{1, 0, 0, 7}, {1.1f, 0, 0, 7}, {1.2f, 0.1f, 0, 7}};
  const auto f = ComputeClusterFeatures(flat, All(flat), FeatureLayout::kFlobot71);
  for (int k = 14; k < 44; ++k) EXPECT_EQ(f[k], 0.0) << k;
  EXPECT_EQ(f[44 + 24], 3.0);
  EXPECT_EQ(f[69], 0.0);
  EXPECT_EQ(f[70], 7.0);
  for (double v : f) EXPECT_TRUE(std::isfinite(v));
}

TEST(ClusterFeaturesTest, RealKittiPedestrianFitsTheTrainedRanges) {
  const LidarCloud cloud = KittiPedestrian();
  const auto f = ComputeClusterFeatures(cloud, All(cloud), FeatureLayout::kFlobot71);
  ASSERT_EQ(f.size(), 71u);
  for (double v : f) EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(f[0], 377.0);
  EXPECT_NEAR(f[1], 8.27 * 8.27 + 1.7 * 1.7, 15.0);  // about 8.4 m away, squared
  const auto ranges = RangeFile("data/models/flobot/pedestrian.range");
  ASSERT_EQ(ranges.size(), 71u);
  // Geometry (count, distance, covariance, inertia, slices) is within what the model was trained
  // on; the intensity block is not comparable (KITTI reflectance is 0-1, the VLP-16's 0-255).
  int inside = 0;
  for (int k = 0; k < 44; ++k) {
    if (f[k] >= ranges[k].first - 1e-9 && f[k] <= ranges[k].second + 1e-9) ++inside;
  }
  EXPECT_GE(inside, 40) << "of the 44 geometric features";
  for (int k : {0, 1, 2, 5, 7}) {
    EXPECT_GE(f[k], ranges[k].first) << k;
    EXPECT_LE(f[k], ranges[k].second) << k;
  }
}

}  // namespace
}  // namespace cleanmap::perception

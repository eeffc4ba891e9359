#include "perception/rgbd/voxel_clusters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace cleanmap::perception {
namespace {

TEST(VoxelClustersTest, AVoxelIsTheMeanOfItsPointsAndColours) {
  VoxelGridBuilder grid(0.1);
  grid.Add(0.01f, 0.02f, 0.03f, 0, 100, 200);
  grid.Add(0.05f, 0.06f, 0.07f, 10, 110, 210);
  grid.Add(-0.01f, 0.0f, 0.0f, 255, 255, 255);  // the next cube over (x < 0)
  const std::vector<Voxel> voxels = grid.Voxels();
  ASSERT_EQ(voxels.size(), 2u);
  EXPECT_NEAR(voxels[0].position.x(), 0.03f, 1e-6);
  EXPECT_NEAR(voxels[0].position.z(), 0.05f, 1e-6);
  EXPECT_EQ(voxels[0].points, 2);
  EXPECT_EQ(voxels[0].r, 5);
  EXPECT_EQ(voxels[0].b, 205);
  EXPECT_EQ(voxels[1].r, 255);
}

// Clusters by brute force: every pair within the tolerance joined (union-find).
std::vector<std::vector<int>> BruteForce(const std::vector<Voxel>& v, double tolerance) {
  std::vector<int> parent(v.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int k) {
    while (parent[static_cast<size_t>(k)] != k) k = parent[static_cast<size_t>(k)];
    return k;
  };
  for (size_t i = 0; i < v.size(); ++i) {
    for (size_t j = i + 1; j < v.size(); ++j) {
      if ((v[i].position - v[j].position).norm() <= tolerance) {
        parent[static_cast<size_t>(root(static_cast<int>(i)))] = root(static_cast<int>(j));
      }
    }
  }
  std::vector<std::vector<int>> groups(v.size());
  for (size_t k = 0; k < v.size(); ++k) {
    groups[static_cast<size_t>(root(static_cast<int>(k)))].push_back(static_cast<int>(k));
  }
  std::erase_if(groups, [](const std::vector<int>& g) { return g.empty(); });
  return groups;
}

TEST(VoxelClustersTest, TheSameClustersAsEveryPairCompared) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Voxel> voxels(1500);
  for (Voxel& v : voxels) v.position = {u(rng), 0.2f * u(rng), u(rng)};
  for (const double tolerance : {0.03, 0.06, 0.1}) {
    auto fast = EuclideanClusters(voxels, tolerance, 1, 1 << 30);
    auto slow = BruteForce(voxels, tolerance);
    for (auto* groups : {&fast, &slow}) {
      for (auto& g : *groups) std::sort(g.begin(), g.end());
      std::sort(groups->begin(), groups->end());
    }
    EXPECT_EQ(fast, slow) << "tolerance " << tolerance;
    EXPECT_GT(slow.size(), 1u);
    EXPECT_LT(slow.size(), voxels.size());
  }
  // Size limits drop clusters, never split them.
  const auto sized = EuclideanClusters(voxels, 0.06, 3, 10);
  for (const auto& g : sized) {
    EXPECT_GE(g.size(), 3u);
    EXPECT_LE(g.size(), 10u);
  }
}

}  // namespace
}  // namespace cleanmap::perception

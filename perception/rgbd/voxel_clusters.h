// Voxel-grid downsampling and Euclidean clustering on hash grids, for the RGB-D leg detector:
// what PCL's VoxelGrid and EuclideanClusterExtraction do, without a k-d tree. On the few
// thousand voxels of a frame's leg band, PCL's tree searches took 20 ms of the detector's 25.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace cleanmap::perception {

struct Voxel {
  Eigen::Vector3f position;     // the mean of its points
  uint8_t r = 0, g = 0, b = 0;  // their mean colour
  int points = 0;
};

// Points added one by one, each to the cube of side `leaf` it falls in.
class VoxelGridBuilder {
 public:
  explicit VoxelGridBuilder(double leaf) : inverse_leaf_(1.0 / leaf) {}
  void Add(float x, float y, float z, uint8_t r, uint8_t g, uint8_t b);
  // One voxel per occupied cube, in the order the cubes were first met.
  std::vector<Voxel> Voxels() const;

 private:
  struct Sum {
    double x = 0, y = 0, z = 0;
    int r = 0, g = 0, b = 0, count = 0;
  };
  double inverse_leaf_;
  std::unordered_map<uint64_t, int> index_;  // cube -> sums_
  std::vector<Sum> sums_;
};

// The groups of voxels joined by chains of neighbours at most `tolerance` apart, each with
// min_size..max_size voxels (others are dropped), as indices into `voxels`.
std::vector<std::vector<int>> EuclideanClusters(const std::vector<Voxel>& voxels, double tolerance,
                                                int min_size, int max_size);

}  // namespace cleanmap::perception

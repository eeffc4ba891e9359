#include "perception/lidar/cloud_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "common/errors.h"
#include "tests/testing/temp_dir.h"

namespace cleanmap::perception {
namespace {

const std::string kData = "../shared/data/pointclouds/";

TEST(CloudIoTest, ReadsAllThreePcdEncodings) {
  CloudReadStats stats;
  // binary, x y z intensity: the real 69k-point scan with 5,032 zero returns.
  const LidarCloud scan = ReadCloudFile(kData + "fast_gicp/251370668.pcd", &stats);
  EXPECT_EQ(stats.points_in_file, 69088u);
  EXPECT_EQ(stats.dropped_zero, 5032u);
  EXPECT_EQ(scan.size(), 69088u - 5032u - stats.dropped_non_finite);
  float max_intensity = 0;
  for (const auto& p : scan) max_intensity = std::max(max_intensity, p.intensity);
  EXPECT_GT(max_intensity, 0.0f);
  // ascii, x y z (no intensity: read as 0).
  const LidarCloud lamppost = ReadCloudFile(kData + "pcl/lamppost.pcd");
  EXPECT_EQ(lamppost.size(), 1771u);
  EXPECT_EQ(lamppost[0].intensity, 0.0f);
  // binary_compressed, x y z.
  EXPECT_EQ(ReadCloudFile(kData + "pcl/car6.pcd").size(), 10031u);
}

TEST(CloudIoTest, ReadsKittiBinClouds) {
  const LidarCloud pedestrian = ReadCloudFile(kData + "kitti/000000_Pedestrian_0.bin");
  ASSERT_EQ(pedestrian.size(), 377u);
  for (const auto& p : pedestrian) {
    EXPECT_GE(p.z, -0.01f);
    EXPECT_LE(p.z, 1.9f);
    EXPECT_GE(p.intensity, 0.0f);
    EXPECT_LE(p.intensity, 1.0f);
  }
}

TEST(CloudIoTest, BadFilesGiveClearErrors) {
  testing::TempDir dir("cloud_io_test");
  // A PCD cut in the middle of its data.
  std::ifstream in(kData + "fast_gicp/251370668.pcd", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir.File("cut.pcd"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THROW(ReadCloudFile(dir.File("cut.pcd")), InvalidInput);
  std::ofstream(dir.File("junk.pcd")) << "not a point cloud\n";
  EXPECT_THROW(ReadCloudFile(dir.File("junk.pcd")), InvalidInput);
  EXPECT_THROW(ReadCloudFile(dir.File("missing.pcd")), InvalidInput);
  // Found by fuzz/fuzz_clouds.cc against PCL's reader (an exception through us, a heap overflow
  // and heap corruption from a crafted header): our parser refuses them all.
  for (const char* name : {"regression-pcd-header-throw", "regression-pcd-field-overflow",
                           "regression-pcd-count-zero"}) {
    std::ifstream f(std::string("fuzz/corpus/fuzz_clouds/") + name, std::ios::binary);
    ASSERT_TRUE(f) << name;
    const std::string crafted((std::istreambuf_iterator<char>(f)),
                              std::istreambuf_iterator<char>());
    EXPECT_THROW(ParsePcdCloud(crafted, name), InvalidInput) << name;
  }
  EXPECT_THROW(ReadCloudFile(dir.File("cloud.las")), InvalidInput);
  try {
    ParseBinCloud(std::string(10, '\0'), "body");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("not a whole number"), std::string::npos);
  }
  // NaN points and zero returns are dropped, and counted.
  const float values[12] = {1, 2, 3, 4, NAN, 0, 0, 1, 0, 0, 0, 7};
  CloudReadStats stats;
  const LidarCloud kept = ParseBinCloud(
      std::string(reinterpret_cast<const char*>(values), sizeof values), "body", &stats);
  EXPECT_EQ(kept.size(), 1u);
  EXPECT_EQ(stats.dropped_non_finite, 1u);
  EXPECT_EQ(stats.dropped_zero, 1u);
  EXPECT_TRUE(ParseBinCloud("", "empty").empty());
  std::ofstream(dir.File("empty.bin"));
  EXPECT_THROW(ReadCloudFile(dir.File("empty.bin")), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::perception

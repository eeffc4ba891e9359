#include "perception/lidar/cloud_io.h"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "common/errors.h"
#include "perception/lidar/pcd_parser.h"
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

// An organised RGB-D cloud (PCL's five_people: 640x480, x y z rgba, binary_compressed), read by
// our parser as PCL's own reader reads it: every point's position and colour.
TEST(CloudIoTest, ReadsOrganisedColouredCloudsAsPclDoes) {
  const std::string path = kData + "pcl/five_people.pcd";
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const PcdCloud ours = ParseOrganisedPcd(bytes, path);
  EXPECT_EQ(ours.width, 640u);
  EXPECT_EQ(ours.height, 480u);
  EXPECT_TRUE(ours.has_rgb);
  pcl::PointCloud<pcl::PointXYZRGBA> theirs;
  ASSERT_EQ(pcl::io::loadPCDFile(path, theirs), 0);
  ASSERT_EQ(ours.points.size(), theirs.size());
  size_t same = 0;
  for (size_t i = 0; i < theirs.size(); ++i) {
    const auto& a = ours.points[i];
    const auto& b = theirs[i];
    const bool position = (std::isnan(a.z) && std::isnan(b.z)) || (a.x == b.x && a.z == b.z);
    same += position && a.r == b.r && a.g == b.g && a.b == b.b;
  }
  EXPECT_EQ(same, theirs.size());
  // A cloud without colour says so.
  EXPECT_FALSE(ParseOrganisedPcd("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n"
                                 "HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
                                 "inline")
                   .has_rgb);
  // Colour written as text: an unsigned field as the integer.
  const PcdCloud text = ParseOrganisedPcd(
      "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 1\nHEIGHT 1\n"
      "POINTS 1\nDATA ascii\n1 2 3 16711935\n",
      "inline");
  EXPECT_EQ(text.points[0].r, 255);
  EXPECT_EQ(text.points[0].g, 0);
  EXPECT_EQ(text.points[0].b, 255);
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

#include "perception/rgbd/upper_body_detector.h"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>

#include "common/errors.h"
#include "perception/rgbd/rgbd_people.h"

namespace cleanmap::perception {
namespace {

const char* const kTemplate = "../shared/data/rgbd/upper_body_template.yaml";

const DepthTemplate& Template() {
  static const DepthTemplate t = ReadUpperBodyTemplate(kTemplate);
  return t;
}

// An organised cloud as the frame it came from (PCL's reader, to check ours against nothing of
// our own making).
RgbdFrame ReadOrganisedCloud(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  if (pcl::io::loadPCDFile(path, cloud) != 0 || cloud.height < 2) return {};
  std::vector<ColouredPoint> points;
  for (const auto& q : cloud) points.push_back({q.x, q.y, q.z, q.r, q.g, q.b});
  return FrameFromOrganisedCloud(points, static_cast<int>(cloud.width),
                                 static_cast<int>(cloud.height), true);
}

TEST(UpperBodyTemplateTest, TheReferenceTemplateIsAHeadAndShoulders) {
  const DepthTemplate& t = Template();
  ASSERT_EQ(t.width, 150);
  ASSERT_EQ(t.height, 150);
  const auto at = [&](int u, int v) { return t.values[static_cast<size_t>(v * t.width + u)]; };
  EXPECT_EQ(at(5, 5), 0);  // background in the top corners...
  EXPECT_EQ(at(144, 5), 0);
  EXPECT_GT(at(75, 40), 0.95);   // ...the head at the top centre...
  EXPECT_EQ(at(20, 40), 0);      // ...with nothing beside it...
  EXPECT_GT(at(20, 140), 0.95);  // ...and the shoulders below, wider
  EXPECT_GT(at(130, 140), 0.95);
}

TEST(UpperBodyTemplateTest, ItsFileIsCheckedBeforeUse) {
  EXPECT_THROW(ParseUpperBodyTemplate("upper_body_detector:\n  x_size: 2\n  y_size: 2\n"
                                      "  upper_body_template:\n    - 0\n    - 1\n    - 1\n"),
               InvalidInput);  // three values for four pixels
  EXPECT_THROW(ParseUpperBodyTemplate("x_size: 1\ny_size: 1\nupper_body_template:\n  - x\n"),
               InvalidInput);
  EXPECT_THROW(ParseUpperBodyTemplate("x_size: -1\ny_size: 1\n"), InvalidInput);
  const DepthTemplate t =
      ParseUpperBodyTemplate("x_size: 1\ny_size: 2\nupper_body_template:\n  - 0\n  - 1.05\n");
  EXPECT_EQ(t.values, (std::vector<float>{0, 1.05f}));
  EXPECT_THROW(ReadUpperBodyTemplate("/nonexistent.yaml"), InvalidInput);
}

TEST(UpperBodiesTest, FivePeopleInARealKinectCloud) {
  const RgbdFrame frame = ReadOrganisedCloud("../shared/data/pointclouds/pcl/five_people.pcd");
  ASSERT_EQ(frame.depth.width, 640);
  EXPECT_NEAR(frame.intrinsics.fx, 525, 30);
  const UpperBodies found =
      DetectUpperBodies(frame.depth, frame.intrinsics, Template(), UpperBodyConfig{});
  ASSERT_TRUE(found.floor);
  // The five walk away from the camera 1.8 to 2.8 m off; their heads' columns, read off the
  // picture, left to right. Each is found once, nothing else is.
  const std::vector<double> heads_u = {90, 195, 335, 425, 545};
  std::vector<int> found_per_head(heads_u.size(), 0);
  for (const UpperBody& b : found.detections) {
    const double u = b.u + b.side / 2.0;
    const auto nearest = std::min_element(heads_u.begin(), heads_u.end(), [&](double a, double c) {
      return std::abs(a - u) < std::abs(c - u);
    });
    EXPECT_LT(std::abs(*nearest - u), 35) << "a box at u = " << u << " on nobody";
    ++found_per_head[static_cast<size_t>(nearest - heads_u.begin())];
    EXPECT_LT(b.score, UpperBodyConfig{}.max_score);
    EXPECT_GT(b.position.z(), 1.6);
    EXPECT_LT(b.position.z(), 3.0);
    EXPECT_GT(b.height, 1.3);  // the box's centre: the chin of people 1.7-1.9 m tall
    EXPECT_LT(b.height, 1.7);
  }
  EXPECT_EQ(found_per_head, std::vector<int>(heads_u.size(), 1));
}

}  // namespace
}  // namespace cleanmap::perception

namespace cleanmap::perception {
namespace {

// PCL's table scene: a mug on a table in front of a wall, from a stereo camera. No one.
TEST(UpperBodiesTest, NoOneAtARealTable) {
  const RgbdFrame frame =
      ReadOrganisedCloud("../shared/data/pointclouds/pcl/table_scene_mug_stereo_textured.pcd");
  ASSERT_EQ(frame.depth.width, 640);
  const UpperBodies found =
      DetectUpperBodies(frame.depth, frame.intrinsics, Template(), UpperBodyConfig{});
  EXPECT_TRUE(found.detections.empty());
}

}  // namespace
}  // namespace cleanmap::perception

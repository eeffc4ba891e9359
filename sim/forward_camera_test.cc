#include "sim/forward_camera.h"

#include <gtest/gtest.h>

#include "perception/rgbd/rgbd_people.h"
#include "perception/rgbd/upper_body_detector.h"
#include "sim/ray_cast.h"

namespace cleanmap::sim {
namespace {

constexpr double kCameraHeight = 0.55;

Eigen::Isometry3d CameraAtOrigin() {
  Eigen::Isometry3d map_from_camera = Eigen::Isometry3d::Identity();
  map_from_camera.translation() = Eigen::Vector3d(0, 0, kCameraHeight);
  return map_from_camera;
}

const perception::DepthTemplate& Template() {
  static const perception::DepthTemplate t =
      perception::ReadUpperBodyTemplate("data/models/rgbd/upper_body_template.yaml");
  return t;
}

// An optical-frame point of the camera at the origin in the map (x forward, y left).
Eigen::Vector2d OnMap(const Eigen::Vector3d& optical) { return {optical.z(), -optical.x()}; }

// A walker `ahead` m ahead, a pillar of a person's height beside them, a wall behind.
World WalkerAndPillar(double ahead = 3.0) {
  World world;
  world.boxes.push_back({{7.8, -10, 0}, {8.2, 10, 3}, 80.0f, true});
  world.boxes.push_back({{2.8, -1.5, 0}, {3.2, -1.1, 1.8}, 60.0f, false});
  BodyPose pose;
  pose.heading = M_PI;  // towards the camera
  pose.stance = 0.25;
  pose.swing = 0.2;
  world.people.push_back(PersonWithBody(1, ahead, 0.3, 0.22, 1.75, pose));
  world.people.back().legs_reflectivity = 30;
  world.people.back().torso_reflectivity = 70;
  return world;
}

TEST(ForwardCameraTest, RendersRegisteredDepthAndColour) {
  const ForwardCameraConfig config;
  const ForwardFrame frame = RenderForwardCamera(WalkerAndPillar(), CameraAtOrigin(), config, 1);
  ASSERT_EQ(frame.depth.width, 640);
  // The floor 2 m ahead: the pixel below the centre where the ray meets it.
  const int v_floor = static_cast<int>(std::lround(239.5 + 525.0 * kCameraHeight / 2.0));
  EXPECT_NEAR(frame.depth.At(320, v_floor), 2000, 30);
  // The wall straight ahead where nothing is in front; the walker's torso 1 m above the floor
  // (they are 0.3 m to the left: left in the image); the pillar on the right.
  EXPECT_NEAR(frame.depth.At(420, 100), 7800, 300);
  const int u_walker = static_cast<int>(std::lround(319.5 - 525.0 * 0.3 / 3.0));
  EXPECT_NEAR(frame.depth.At(u_walker, 150), 2880, 60);
  EXPECT_NEAR(frame.depth.At(560, 150), 2800, 60);
  EXPECT_NE(frame.color.At(u_walker, 150, 0), frame.color.At(420, 100, 0));
}

TEST(ForwardCameraTest, TheUpperBodyDetectorFindsTheWalkerNotThePillar) {
  const ForwardCameraConfig config;
  const ForwardFrame frame = RenderForwardCamera(WalkerAndPillar(), CameraAtOrigin(), config, 2);
  const auto found = perception::DetectUpperBodies(frame.depth, config.intrinsics, Template(),
                                                   perception::UpperBodyConfig{});
  ASSERT_TRUE(found.floor);
  EXPECT_NEAR(found.floor->offset, kCameraHeight, 0.01);
  EXPECT_GE(found.regions, 2);  // the pillar is person-sized; its shape is not a person's
  ASSERT_EQ(found.detections.size(), 1u);
  const Eigen::Vector2d at = OnMap(found.detections[0].position);
  EXPECT_NEAR(at.x(), 3.0, 0.2);
  EXPECT_NEAR(at.y(), 0.3, 0.1);
}

// From 0.55 m, with the Xtion's 45 degrees of view upwards-and-downwards, a head is in view from
// about 2.7 m on; out to the detector's 7 m the walker is found where they are.
TEST(ForwardCameraTest, TheUpperBodyDetectorFindsTheWalkerOutToSevenMetres) {
  const ForwardCameraConfig config;
  for (const double ahead : {1.5, 4.5, 6.5}) {
    const ForwardFrame frame =
        RenderForwardCamera(WalkerAndPillar(ahead), CameraAtOrigin(), config, 5);
    const auto found = perception::DetectUpperBodies(frame.depth, config.intrinsics, Template(),
                                                     perception::UpperBodyConfig{});
    if (ahead < 2) {
      EXPECT_TRUE(found.detections.empty()) << "the head is out of view at " << ahead << " m";
      continue;
    }
    ASSERT_EQ(found.detections.size(), 1u) << ahead << " m";
    const Eigen::Vector2d at = OnMap(found.detections[0].position);
    EXPECT_NEAR(at.x(), ahead, 0.2);
    EXPECT_NEAR(at.y(), 0.3, 0.1);
  }
}

TEST(ForwardCameraTest, TheLegDetectorPairsTheWalkersLegs) {
  const ForwardCameraConfig config;
  const ForwardFrame frame = RenderForwardCamera(WalkerAndPillar(), CameraAtOrigin(), config, 3);
  const auto found = perception::DetectRgbdLegs(
      perception::ColouredPoints({frame.depth, frame.color, config.intrinsics}),
      perception::RgbdLegConfig{});
  ASSERT_TRUE(found.floor);
  ASSERT_EQ(found.pairs.size(), 1u);
  const Eigen::Vector2d at = OnMap(found.pairs[0].position);
  EXPECT_NEAR(at.x(), 3.0, 0.2);
  EXPECT_NEAR(at.y(), 0.3, 0.15);
}

TEST(ForwardCameraTest, AQuarterResolutionFrameFindsTheSamePerson) {
  ForwardCameraConfig config;
  config.width = 320;
  config.height = 240;
  config.intrinsics = ForwardIntrinsics(320);
  const ForwardFrame frame = RenderForwardCamera(WalkerAndPillar(), CameraAtOrigin(), config, 4);
  const auto found = perception::DetectUpperBodies(frame.depth, config.intrinsics, Template(),
                                                   perception::UpperBodyConfig{});
  ASSERT_EQ(found.detections.size(), 1u);
  EXPECT_NEAR(OnMap(found.detections[0].position).x(), 3.0, 0.2);
}

}  // namespace
}  // namespace cleanmap::sim

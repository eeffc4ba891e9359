#include "perception/floor/floor_model.h"

#include <gtest/gtest.h>

#include "common/errors.h"
#include "tests/testing/floor_scene.h"

namespace cleanmap::perception {
namespace {

// The fraction of true floor pixels whose height is within 3 sigma of the model.
double FloorFit(const testing::FloorSceneFrame& scene, const FloorModel& model) {
  const auto& k = testing::DefaultFloorCamera().intrinsics;
  const DepthNoiseModel noise;
  int within = 0, floor = 0;
  for (int v = 0; v < scene.frame.depth.height; v += 2) {
    for (int u = 0; u < scene.frame.depth.width; u += 2) {
      const uint16_t mm = scene.frame.depth.At(u, v);
      if (mm == 0 || scene.object_truth.At(u, v) != 0) continue;
      const double z = mm / 1000.0;
      ++floor;
      within += std::abs(model.Height(BackProject(k, u, v, z))) <= 3 * noise.Sigma(z);
    }
  }
  return static_cast<double>(within) / floor;
}

TEST(FloorModelTest, CurvedModelFollowsAGentlyCurvedFloor) {
  testing::FloorSceneConfig s = testing::StandardFloorScene();
  s.sag_m = 0.02;  // 2 cm over a metre: more than the noise band at 1 m
  const auto scene = testing::RenderFloorScene(s);
  FloorModelConfig flat;
  flat.curved = false;
  const FloorModel plane = FitFloor(scene.frame.depth, s.camera.intrinsics, {}, flat);
  const FloorModel curved = FitFloor(scene.frame.depth, s.camera.intrinsics, {}, {});
  const double plane_fit = FloorFit(scene, plane), curved_fit = FloorFit(scene, curved);
  EXPECT_GT(curved_fit, 0.97);
  // The plane leaves out several times more of the floor than the curved surface does.
  EXPECT_LT(1 - curved_fit, (1 - plane_fit) / 4)
      << "plane " << plane_fit << " curved " << curved_fit;
  // The normal points up, towards the camera: in the optical frame (y down) its y is negative,
  // tilted by the camera's 50 degree pitch.
  EXPECT_NEAR(std::acos(-curved.normal.y()), 50.0 * M_PI / 180.0, 3.0 * M_PI / 180.0);
  // The camera stands 0.55 m above the floor's lowest point; below it (x = 0.3) the curved floor
  // is higher by the sag, and the curved model knows.
  EXPECT_NEAR(curved.Height(Eigen::Vector3d::Zero()), 0.55 - testing::FloorHeightAt(s, 0.3, 0),
              0.005);
}

TEST(FloorModelTest, RaysMeetTheSurface) {
  const auto scene = testing::RenderFloorScene(testing::StandardFloorScene());
  const auto& k = testing::DefaultFloorCamera().intrinsics;
  const FloorModel model = FitFloor(scene.frame.depth, k, {}, {});
  const auto hit = model.Intersect(k, 320, 400);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(model.Height(*hit), 0.0, 1e-6);
  const double measured = scene.frame.depth.At(320, 400) / 1000.0;
  EXPECT_NEAR(hit->z(), measured, 0.01);
  EXPECT_FALSE(model.Intersect(k, 320, -5000));  // above the horizon
}

TEST(FloorModelTest, NoFloorIsAClearError) {
  DepthImage empty(64, 48);
  EXPECT_THROW(FitFloor(empty, {}, {}, {}), InvalidInput);
  DepthImage wall(64, 48, 1000);  // everything at 1 m: a wall facing the camera is a plane too
  EXPECT_NO_THROW(FitFloor(wall, {}, {}, {}));
  MaskImage small_mask(10, 10);
  EXPECT_THROW(FitFloor(wall, {}, small_mask, {}), InvalidInput);
}

}  // namespace
}  // namespace cleanmap::perception

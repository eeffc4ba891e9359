// The appearance dirt detector on generated floors (sim/floor_render.h): the floor's own pattern,
// shadows and lamps are not dirt; spills and 1 cm crumbs are. Seeds 21-23 are this test's: the
// detector was tuned on 1-20, and bench/dirt_accuracy scores it on 1001-1020.
#include "perception/floor/floor_appearance.h"

#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "perception/floor/dirt_detector.h"
#include "perception/floor/dirt_eval.h"
#include "perception/floor/floor_pipeline.h"
#include "tests/testing/floor_scene.h"

namespace cleanmap::perception {
namespace {

// The robot's approach: `frames` frames 0.35 m apart ending at the scene's pose, through one
// floor model; returns the last frame's result.
FloorFrameResult Approach(const testing::FloorSceneConfig& scene, FloorAppearanceModel& model,
                          int frames = 4, const FloorPipelineConfig* config = nullptr) {
  const FloorPipelineConfig& c = config ? *config : scene.camera;
  FloorFrameResult last;
  for (int back = frames - 1; back >= 0; --back) {
    testing::FloorSceneConfig s = scene;
    s.pose.x -= 0.35 * back * std::cos(scene.pose.yaw);
    s.pose.y -= 0.35 * back * std::sin(scene.pose.yaw);
    s.seed = scene.seed * 13u + static_cast<unsigned>(back);
    last = ProcessFloorFrame(testing::RenderFloorScene(s).frame, c, &model);
  }
  return last;
}

double DirtyShare(const FloorFrameResult& r) {
  int64_t floor = 0, dirty = 0;
  for (size_t k = 0; k < r.dirt.mask.data.size(); ++k) {
    floor += r.segmentation.floor.data[k] != 0;
    dirty += r.dirt.mask.data[k] != 0;
  }
  return static_cast<double>(dirty) / static_cast<double>(std::max<int64_t>(1, floor));
}

testing::FloorSceneConfig Clean(testing::FloorSceneConfig s) {
  s.spills.clear();
  s.crumbs.clear();
  return s;
}

// Dark grout every 25-60 cm: every crossing was an outlier of the reference detector's block
// statistics; to the appearance model grout is a colour the floor has everywhere.
TEST(FloorAppearanceTest, GroutAndItsCrossingsAreFloor) {
  for (unsigned seed = 21; seed <= 23; ++seed) {
    const auto scene = Clean(testing::GeneratedFloor(testing::FloorKind::kDarkGroutTiles, seed));
    FloorAppearanceModel model;
    const double appearance = DirtyShare(Approach(scene, model));
    FloorPipelineConfig reference = scene.camera;
    reference.dirt.reference = true;
    const double flobot =
        DirtyShare(ProcessFloorFrame(testing::RenderFloorScene(scene).frame, reference));
    std::cout << "seed " << seed << ": clean floor called dirt " << 100 * appearance
              << " % (reference " << 100 * flobot << " %)\n";
    EXPECT_LT(appearance, 0.01);
    EXPECT_GT(flobot, 2 * appearance);
  }
}

// A plain floor with sensor noise, for cases drawn by hand.
ColorImage NoisyFloor(unsigned seed) {
  ColorImage image(640, 480);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> noise(-10, 10);  // the tiles' speckle
  for (size_t p = 0; p < image.data.size() / 3; ++p) {
    const int n = noise(rng);
    image.data[3 * p] = static_cast<uint8_t>(200 + n);
    image.data[3 * p + 1] = static_cast<uint8_t>(192 + n);
    image.data[3 * p + 2] = static_cast<uint8_t>(178 + n);
  }
  return image;
}

// Pixels u0..u1 x v0..v1 set to the floor's colour less `by` grey levels, without noise (grout is
// smoother than the tiles' speckle).
void Paint(ColorImage& image, int u0, int u1, int v0, int v1, int by) {
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      uint8_t* p = &image.Row(v)[3 * u];
      p[0] = static_cast<uint8_t>(200 - by), p[1] = static_cast<uint8_t>(192 - by);
      p[2] = static_cast<uint8_t>(178 - by);
    }
  }
}

// A joint the model has not met, faint (14 grey levels darker: nearly novel, under the threshold)
// with darker dashes (24 levels: over it), as a far joint in a shadow looks: the dashes are floor,
// because the faint joint joins them into a line. A crumb on the joint is still dirt. Without the
// rule (dash_max_width_px 0) the dashes are dirt.
TEST(FloorAppearanceTest, DashesOfAFaintJointAreFloor) {
  const MaskImage floor(640, 480, 255);
  DirtDetectorConfig config;
  FloorAppearanceModel learnt(config.appearance);
  for (unsigned seed = 1; seed <= 3; ++seed) DetectDirt(NoisyFloor(seed), floor, config, &learnt);
  ColorImage image = NoisyFloor(9);
  Paint(image, 40, 600, 200, 202, 14);
  for (int u = 40; u + 8 <= 600; u += 24) Paint(image, u, u + 8, 200, 202, 24);
  Paint(image, 300, 308, 197, 205, 60);  // a 2 cm crumb on the joint
  auto dirty_on = [&](const DirtResult& r, int u0, int u1, int v) {
    int dirty = 0;
    for (int u = u0; u < u1; ++u) dirty += r.mask.At(u, v) != 0;
    return dirty;
  };
  FloorAppearanceModel model = learnt, plain_model = learnt;
  const DirtResult with_rule = DetectDirt(image, floor, config, &model);
  DirtDetectorConfig no_rule = config;
  no_rule.dash_max_width_px = 0;
  const DirtResult without_rule = DetectDirt(image, floor, no_rule, &plain_model);
  const int dashes = dirty_on(with_rule, 40, 290, 200) + dirty_on(with_rule, 320, 600, 200);
  const int plain_dashes =
      dirty_on(without_rule, 40, 290, 200) + dirty_on(without_rule, 320, 600, 200);
  std::cout << "joint pixels called dirt: " << dashes << " (" << plain_dashes
            << " without the dash rule); crumb " << dirty_on(with_rule, 300, 308, 201) << " of 8\n";
  EXPECT_GT(plain_dashes, 100);
  EXPECT_LT(dashes, plain_dashes / 10);
  EXPECT_GE(dirty_on(with_rule, 300, 308, 201), 6);
}

// A person's soft shadow and a shelf's band darken the floor without changing its colour.
TEST(FloorAppearanceTest, ShadowsAreNotDirt) {
  auto scene = Clean(testing::GeneratedFloor(testing::FloorKind::kGlossyTiles, 22));
  scene.highlights.clear();
  scene.shadows = {{scene.pose.x + 0.9 * std::cos(scene.pose.yaw),
                    scene.pose.y + 0.9 * std::sin(scene.pose.yaw), 0.3, 0.18, 0.5, 0.45, 0.06}};
  FloorAppearanceModel model;
  // The shadow is new in the last frame: the frames before did not see it.
  testing::FloorSceneConfig before = scene;
  before.shadows.clear();
  Approach(before, model, 3);
  const auto r = ProcessFloorFrame(testing::RenderFloorScene(scene).frame, scene.camera, &model);
  std::cout << "shadowed floor called dirt " << 100 * DirtyShare(r) << " %\n";
  EXPECT_LT(DirtyShare(r), 0.01);
}

// Lamps reflected by a glossy floor saturate the camera: glare, never dirt.
TEST(FloorAppearanceTest, LampReflectionsAreGlare) {
  auto scene = Clean(testing::GeneratedFloor(testing::FloorKind::kMarble, 21));
  scene.highlights = {{200, 150, 50}, {450, 330, 45}};
  FloorAppearanceModel model;
  const auto r = Approach(scene, model);
  EXPECT_GT(r.dirt.glare_pixels, 2000);
  EXPECT_LT(DirtyShare(r), 0.01);
}

// Every kind of floor, with its spills, crumbs, lamps and shadows, as a mission meets it.
TEST(FloorAppearanceTest, SpillsAndCrumbsAreFoundOnEveryFloor) {
  for (testing::FloorKind kind : testing::kFloorKinds) {
    DirtEvaluation eval;
    for (unsigned seed = 21; seed <= 23; ++seed) {
      const auto scene = testing::GeneratedFloor(kind, seed);
      FloorAppearanceModel model;
      const auto r = Approach(scene, model);
      const auto truth = testing::RenderFloorScene(scene);
      eval.Add(r.dirt.pixel_score, truth.dirt_truth, r.dirt.mask, r.segmentation.floor);
    }
    std::cout << testing::FloorKindName(kind) << ": AUC " << eval.Auc() << " recall "
              << eval.Recall() << " FPR " << eval.FalsePositiveRate() << "\n";
    EXPECT_GT(eval.Recall(), 0.8) << testing::FloorKindName(kind);
    EXPECT_LT(eval.FalsePositiveRate(), 0.02) << testing::FloorKindName(kind);
  }
}

// 1 cm crumbs on a clean floor the model knows: each one is found.
TEST(FloorAppearanceTest, CentimetreCrumbsAreFound) {
  auto scene = Clean(testing::GeneratedFloor(testing::FloorKind::kDarkGroutTiles, 23));
  scene.highlights.clear();
  FloorAppearanceModel model;
  Approach(scene, model, 3);
  const double c = std::cos(scene.pose.yaw), s = std::sin(scene.pose.yaw);
  for (int k = 0; k < 8; ++k) {
    const double ahead = 0.6 + 0.09 * k, side = (k % 2 ? 0.2 : -0.2);
    scene.crumbs.emplace_back(scene.pose.x + c * ahead - s * side,
                              scene.pose.y + s * ahead + c * side, 0.005);
  }
  scene.crumb_rgb = {150, 95, 45};
  const auto frame = testing::RenderFloorScene(scene);
  const auto r = ProcessFloorFrame(frame.frame, scene.camera, &model);
  int found = 0, visible = 0;
  for (const auto& crumb : scene.crumbs) {
    bool seen = false, hit = false;
    for (int v = 0; v < frame.frame.color.height; ++v) {
      for (int u = 0; u < frame.frame.color.width; ++u) {
        if (!frame.dirt_truth.At(u, v)) continue;
        const auto p = r.floor.Intersect(scene.camera.intrinsics, u, v);
        if (!p) continue;
        const Eigen::Vector3d m = MapFromCamera(scene.camera, scene.pose, *p);
        if (std::hypot(m.x() - crumb.x(), m.y() - crumb.y()) > 0.008) continue;
        seen = true;
        hit |= r.dirt.mask.At(u, v) != 0;
      }
    }
    visible += seen;
    found += hit;
  }
  std::cout << "crumbs found " << found << " of " << visible << "\n";
  EXPECT_GE(visible, 7);
  EXPECT_EQ(found, visible);
}

// Driving from tiles onto planks: most of the view is novel, so the model starts again rather
// than calling the new floor dirt.
TEST(FloorAppearanceTest, AnotherFloorIsLearntAfresh) {
  FloorAppearanceModel model;
  Approach(Clean(testing::GeneratedFloor(testing::FloorKind::kCheckerboard, 21)), model, 2);
  EXPECT_EQ(model.restarts(), 1);
  const auto r =
      Approach(Clean(testing::GeneratedFloor(testing::FloorKind::kPlanks, 21)), model, 1);
  EXPECT_EQ(model.restarts(), 2);
  EXPECT_LT(DirtyShare(r), 0.01);
}

}  // namespace
}  // namespace cleanmap::perception

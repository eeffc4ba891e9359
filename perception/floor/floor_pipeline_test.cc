#include "perception/floor/floor_pipeline.h"

#include <gtest/gtest.h>

#include <iostream>

#include "common/errors.h"
#include "perception/floor/dirt_eval.h"
#include "perception/floor/image_io.h"
#include "tests/testing/floor_scene.h"

namespace cleanmap::perception {
namespace {

FloorFrameResult Process(const testing::FloorSceneFrame& scene) {
  return ProcessFloorFrame(scene.frame, testing::DefaultFloorCamera());
}

TEST(FloorPipelineTest, FindsTheTwoCentimetreLidAndTheBox) {
  const auto scene = testing::RenderFloorScene(testing::StandardFloorScene());
  const FloorFrameResult r = Process(scene);
  for (const auto& o : r.objects) {
    std::cout << "object at " << o.x << ", " << o.y << " h " << o.height_m << " w " << o.width_m
              << " l " << o.length_m << " px " << o.pixels << "\n";
  }
  ASSERT_EQ(r.objects.size(), 2u);
  const auto& lid = r.objects[0].height_m < r.objects[1].height_m ? r.objects[0] : r.objects[1];
  const auto& box = r.objects[0].height_m < r.objects[1].height_m ? r.objects[1] : r.objects[0];
  EXPECT_NEAR(lid.height_m, 0.02, 0.006);
  EXPECT_NEAR(lid.x, 1.36, 0.06);
  EXPECT_NEAR(lid.y, 0.01, 0.06);
  EXPECT_NEAR(box.height_m, 0.06, 0.01);
  EXPECT_NEAR(box.x, 0.76, 0.06);
  EXPECT_NEAR(box.y, 0.21, 0.06);
  // No dirt where the objects are.
  for (size_t k = 0; k < scene.object_truth.data.size(); ++k) {
    if (scene.object_truth.data[k] != 0) {
      ASSERT_EQ(r.dirt.mask.data[k], 0) << k;
    }
  }
}

TEST(FloorPipelineTest, DirtScoresSeparateSpillsAndCrumbsFromTheFloor) {
  DirtEvaluation eval;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto scene = testing::RenderFloorScene(testing::StandardFloorScene(seed));
    const FloorFrameResult r = Process(scene);
    eval.Add(r.dirt.pixel_score, scene.dirt_truth, r.dirt.mask, r.segmentation.floor);
  }
  std::cout << "AUC " << eval.Auc() << " IoU " << eval.Iou() << "\n";
  for (const auto& p : eval.Roc(10))
    std::cout << p.threshold << " " << p.tpr << " " << p.fpr << "\n";
  // Measured 0.999 and 0.80: decisions at half resolution blur the rims of 6 mm crumbs, and the
  // lamp's reflection is glare, neither dirt nor floor.
  EXPECT_GT(eval.Auc(), 0.98);
  EXPECT_GT(eval.Iou(), 0.6);
}

TEST(FloorPipelineTest, DirtyCellsAreWhereTheSpillIs) {
  testing::FloorSceneConfig s = testing::StandardFloorScene();
  s.highlights.clear();
  // The spill lies 1.1 m ahead, where a cell has fewer samples than a mission waits for (it sees
  // the cell closer in the next frame); this one frame is judged on every cell it shows well.
  FloorPipelineConfig config = testing::DefaultFloorCamera();
  config.min_cell_pixels = 30;
  // As in a mission, the floor model has seen the floor before: a frame from 0.4 m back, where the
  // spill is at the far edge of the view. (Learning from this frame alone, the large spill can
  // become a component of the floor: see the README's single-frame figures.)
  FloorAppearanceModel model(config.dirt.appearance);
  testing::FloorSceneConfig before = s;
  before.pose.x -= 0.4;
  ProcessFloorFrame(testing::RenderFloorScene(before).frame, config, &model);
  const FloorFrameResult r = ProcessFloorFrame(testing::RenderFloorScene(s).frame, config, &model);
  int spill_dirty = 0, clean_dirty = 0, clean = 0;
  for (const auto& c : r.cells) {
    // Cells with spill pixels; cells far from spill and crumbs are clean (blocks near dirt
    // overlap a neighbouring cell by up to a block, hence the margin).
    bool spill = false;  // a spill disc reaches into the cell (10 cm either side of its centre)
    for (const auto& d : s.spills[0].discs) {
      const double dx = std::max(0.0, std::abs(d.x() - c.x) - 0.1);
      const double dy = std::max(0.0, std::abs(d.y() - c.y) - 0.1);
      spill |= std::hypot(dx, dy) < d.z() - 0.02;
    }
    if (spill) spill_dirty += c.dirty;
    if (std::hypot(c.x - 1.1, c.y - 0.25) > 0.25 && std::hypot(c.x - 0.95, c.y + 0.3) > 0.25) {
      ++clean;
      clean_dirty += c.dirty;
    }
  }
  std::cout << "cells " << r.cells.size() << " spill dirty " << spill_dirty << " clean " << clean
            << " clean dirty " << clean_dirty << "\n";
  EXPECT_GE(spill_dirty, 2);
  EXPECT_GT(clean, 10);
  EXPECT_LE(clean_dirty, clean / 10);
}

TEST(FloorPipelineTest, BadInputIsAClearError) {
  const auto scene = testing::RenderFloorScene(testing::StandardFloorScene());
  FloorFrame mismatch = scene.frame;
  mismatch.depth = DepthImage(320, 240, 1000);
  try {
    ProcessFloorFrame(mismatch, testing::DefaultFloorCamera());
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("same size"), std::string::npos);
  }
  FloorFrame zero = scene.frame;
  zero.depth = DepthImage(640, 480);
  try {
    ProcessFloorFrame(zero, testing::DefaultFloorCamera());
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("all zero"), std::string::npos);
  }
  // An 8-bit image where a 16-bit depth image belongs.
  try {
    DecodeDepth(EncodePng(MaskImage(8, 8, 3)), "depth.png");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("16-bit single-channel"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DecodeColor("not a png", "colour"), InvalidInput);
  const DepthImage round = DecodeDepth(EncodePng(scene.frame.depth), "depth");
  EXPECT_EQ(round.data, scene.frame.depth.data);
}

}  // namespace
}  // namespace cleanmap::perception

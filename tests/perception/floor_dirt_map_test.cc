// Floor perception into the map store: frames of a robot driving over a spill, with a glossy
// highlight that moves in the image from frame to frame, become one observation per map cell per
// frame; the highlight is glare, never dirt, and the map store's temporal median keeps the spill.
// And the floor model on real data: PCL's organised table-top scene gives its plane and the objects
// on it.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <Eigen/Dense>
#include <iostream>
#include <map>

#include "maps/dirt_filter.h"
#include "perception/floor/floor_objects.h"
#include "perception/floor/floor_pipeline.h"
#include "tests/testing/floor_scene.h"

namespace cleanmap {
namespace {

using perception::FloorCellObservation;

TEST(FloorDirtMapTest, TheSpillStaysAndTheMovingHighlightIsNeverDirt) {
  const std::vector<Eigen::Vector3d> highlights = {{430, 300, 40}, {200, 400, 40}, {560, 380, 40}};
  std::vector<maps::DirtObservation> observations;
  std::vector<geometry::CellIndex> highlight_cells;  // where the lamp's reflection lay
  const geometry::GridGeometry grid(0.2);
  perception::FloorAppearanceModel site_floor;  // carried from frame to frame, as a mission does
  for (int f = 0; f < 3; ++f) {
    testing::FloorSceneConfig s = testing::StandardFloorScene(10 + f);
    s.pose = {0.04 * f, 0.0, 0.0};
    s.highlights = {highlights[static_cast<size_t>(f)]};
    const auto scene = testing::RenderFloorScene(s);
    const auto r = perception::ProcessFloorFrame(scene.frame, s.camera, &site_floor);
    // The reflection saturates the camera: glare, left out rather than called dirt.
    EXPECT_GT(r.dirt.glare_pixels, 1000) << f;
    const double t = 1.8e9 + 0.5 * f;
    for (const FloorCellObservation& c : r.cells) {
      observations.push_back({t, c.x, c.y, c.score, c.dirty});
    }
    const auto hit =
        r.floor.Intersect(s.camera.intrinsics, s.highlights[0].x(), s.highlights[0].y());
    ASSERT_TRUE(hit);
    const Eigen::Vector3d p = perception::MapFromCamera(s.camera, s.pose, *hit);
    const geometry::CellIndex cell = grid.CellOf({p.x(), p.y()});
    highlight_cells.push_back(cell);
    for (const FloorCellObservation& c : r.cells) {
      if (grid.CellOf({c.x, c.y}) == cell) {
        EXPECT_FALSE(c.dirty) << "frame " << f;
      }
    }
  }
  std::map<geometry::CellIndex, maps::CellDirtState> states;
  for (const auto& state : maps::MedianFilterDirt(grid, observations)) {
    states[state.cell] = state;
  }
  for (const auto& cell : highlight_cells) {
    if (states.count(cell)) {
      EXPECT_FALSE(states[cell].dirty) << cell.i << "," << cell.j;
    }
  }
  // The spill, seen dirty in every frame, stays.
  const auto spill = states.find(grid.CellOf({1.1, 0.25}));
  ASSERT_NE(spill, states.end());
  EXPECT_TRUE(spill->second.dirty);
  EXPECT_EQ(spill->second.observations, 3);
  EXPECT_GE(spill->second.dirty_observations, 2);
  // Away from the spill and the crumbs, the median map is clean everywhere.
  int clean = 0;
  for (const auto& [cell, state] : states) {
    const double x = (cell.i + 0.5) * 0.2, y = (cell.j + 0.5) * 0.2;
    if (std::hypot(x - 1.1, y - 0.25) < 0.25 || std::hypot(x - 0.95, y + 0.3) < 0.25) continue;
    ++clean;
    EXPECT_FALSE(state.dirty) << x << "," << y << ": " << state.dirty_observations << " of "
                              << state.observations;
  }
  EXPECT_GT(clean, 15);
}

// The organised stereo cloud to colour + depth images with intrinsics fitted to it.
struct RealFrame {
  perception::ColorImage color;
  perception::DepthImage depth;
  perception::CameraIntrinsics intrinsics;
};

RealFrame LoadTableScene() {
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  if (pcl::io::loadPCDFile("../shared/data/pointclouds/pcl/table_scene_mug_stereo_textured.pcd",
                           cloud) != 0) {
    ADD_FAILURE() << "cannot read the table scene";
    return {};
  }
  RealFrame f;
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  f.color = perception::ColorImage(w, h);
  f.depth = perception::DepthImage(w, h);
  // u = fx x/z + cx and v = fy y/z + cy, by least squares over the valid points.
  Eigen::Matrix2d au = Eigen::Matrix2d::Zero(), av = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bu = Eigen::Vector2d::Zero(), bv = Eigen::Vector2d::Zero();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const auto& p = cloud.at(u, v);
      f.color.At(u, v, 0) = p.r, f.color.At(u, v, 1) = p.g, f.color.At(u, v, 2) = p.b;
      if (!std::isfinite(p.z) || p.z <= 0) continue;
      f.depth.At(u, v) = static_cast<uint16_t>(std::lround(p.z * 1000.0f));
      const Eigen::Vector2d xu(p.x / p.z, 1.0), yv(p.y / p.z, 1.0);
      au += xu * xu.transpose(), bu += xu * u;
      av += yv * yv.transpose(), bv += yv * v;
    }
  }
  const Eigen::Vector2d ku = au.ldlt().solve(bu), kv = av.ldlt().solve(bv);
  f.intrinsics = {ku(0), kv(0), ku(1), kv(1)};
  return f;
}

TEST(FloorRealDataTest, TableSceneGivesThePlaneAndTheObjectsOnIt) {
  const RealFrame f = LoadTableScene();
  ASSERT_FALSE(f.depth.empty());
  std::cout << "intrinsics " << f.intrinsics.fx << " " << f.intrinsics.fy << " " << f.intrinsics.cx
            << " " << f.intrinsics.cy << "\n";
  perception::FloorModelConfig config;
  const auto plane = perception::FitFloor(f.depth, f.intrinsics, {}, config);
  std::cout << "inliers " << plane.inlier_fraction << " normal " << plane.normal.transpose()
            << " camera height " << plane.Height(Eigen::Vector3d::Zero()) << "\n";
  const auto seg = perception::SegmentFloor(f.depth, f.intrinsics, plane, {}, config.noise, {});
  for (const auto& o : seg.objects) {
    std::cout << "object px " << o.pixels << " h " << o.height_m << " w " << o.width_m << " l "
              << o.length_m << " at " << o.centroid.transpose() << "\n";
  }
  EXPECT_GT(plane.inlier_fraction, 0.5);
  // The mug: the largest object, about 11 cm tall with a footprint of about 8 x 13 cm, some
  // 0.8 m from the camera; anything else found is a fragment of it (its handle, its rim).
  ASSERT_FALSE(seg.objects.empty());
  const auto mug =
      *std::max_element(seg.objects.begin(), seg.objects.end(),
                        [](const auto& a, const auto& b) { return a.pixels < b.pixels; });
  EXPECT_GT(mug.pixels, 5000);
  EXPECT_NEAR(mug.height_m, 0.11, 0.03);
  EXPECT_NEAR(std::max(mug.width_m, mug.length_m), 0.12, 0.04);
  EXPECT_NEAR(mug.centroid.norm(), 0.8, 0.1);
  for (const auto& o : seg.objects) {
    EXPECT_LT((o.centroid - mug.centroid).norm(), 0.1) << o.pixels;
  }
}

}  // namespace
}  // namespace cleanmap

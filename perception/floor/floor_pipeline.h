// One floor RGB-D frame end to end: the floor surface, the objects on it, dirt, and what the frame
// says about each map cell it saw: one observation per cell per frame (dirty or clean), which the
// map store's temporal median filter turns into the mission's dirt layer.
//
// Two stages, so a mission's frames can be perceived in parallel while the floor's appearance is
// learnt in time order: PerceiveFloorFrame (pure: the floor surface, objects, which map cell each
// floor pixel shows) and DecideFloorDirt (dirt with the mission's floor model, which it updates,
// and the cells' verdicts). ProcessFloorFrame runs both.
#pragma once

#include <cmath>
#include <vector>

#include "geometry/frames.h"
#include "perception/floor/dirt_detector.h"
#include "perception/floor/floor_model.h"
#include "perception/floor/floor_objects.h"

namespace cleanmap::perception {

inline geometry::Extrinsics DefaultFloorCameraMount() {
  geometry::Extrinsics e;
  e.translation = {0.3, 0.0, 0.55};
  e.pitch = 50.0 * M_PI / 180.0;
  return e;
}

struct FloorPipelineConfig {
  CameraIntrinsics intrinsics;
  // Camera body frame (x forward, y left, z up) in the robot frame; by default 0.55 m up at the
  // robot's front, pitched 50 degrees down at the floor ahead.
  geometry::Extrinsics extrinsics = DefaultFloorCameraMount();
  FloorModelConfig floor;
  FloorObjectConfig objects;
  DirtDetectorConfig dirt;
  double cell_size_m = 0.2;           // the site's grid
  double cell_dirty_fraction = 0.05;  // a cell is dirty in a frame if this share of its pixels is
  // Fewer projected floor samples: the cell was not seen well enough to judge. A cell at the far
  // edge of the view has some 45 samples, too few to show a 7 cm spill with min_cell_dirt_samples,
  // so its "clean" would outvote the nearer frames in the median.
  int min_cell_pixels = 120;
  // ...and at least this many of its samples must be dirt: one lone dirt block (16 x 16 px are
  // 16 samples at stride 4), e.g. a grout crossing, does not make a cell dirty.
  int min_cell_dirt_samples = 24;
  int projection_stride_px = 4;  // project every n-th pixel in both directions
};

struct FloorFrame {
  ColorImage color;
  DepthImage depth;
  MaskImage ignore;       // optional: pixels to leave out (e.g. projected laser markings)
  geometry::Pose2D pose;  // robot pose in the map frame at the frame's time
};

struct MapFloorObject {
  double x = 0, y = 0;  // map frame, centre of the footprint
  double width_m = 0, length_m = 0, height_m = 0;
  int pixels = 0;
};

struct FloorCellObservation {
  double x = 0, y = 0;  // map frame, the cell centre
  double score = 0;     // mean dirt score of the cell's pixels
  bool dirty = false;
  int pixels = 0;
};

struct FloorFrameResult {
  FloorModel floor;
  FloorSegmentation segmentation;
  DirtResult dirt;
  std::vector<MapFloorObject> objects;
  std::vector<FloorCellObservation> cells;
};

void ValidateFloorPipelineConfig(const FloorPipelineConfig& config);

// A frame after the first stage: everything but dirt and the cells' verdicts.
struct PerceivedFloor {
  FloorFrameResult result;  // floor, segmentation, objects
  ColorImage color;
  struct CellPixels {
    double x = 0, y = 0;          // map frame, the cell centre
    std::vector<int32_t> pixels;  // v * width + u of the projected floor samples
  };
  std::vector<CellPixels> cells;  // sorted by (x, y)
};

// Throws InvalidInput for empty images, colour and depth of different sizes, a depth image
// without valid pixels, or no floor in view.
PerceivedFloor PerceiveFloorFrame(const FloorFrame& frame, const FloorPipelineConfig& config);
// `memory` (may be null: this frame alone) is the floor appearance model of the mission.
FloorFrameResult DecideFloorDirt(PerceivedFloor perceived, const FloorPipelineConfig& config,
                                 FloorAppearanceModel* memory);
FloorFrameResult ProcessFloorFrame(const FloorFrame& frame, const FloorPipelineConfig& config,
                                   FloorAppearanceModel* memory = nullptr);

// The map-frame point of a camera-frame point, for this config and robot pose.
Eigen::Vector3d MapFromCamera(const FloorPipelineConfig& config, const geometry::Pose2D& pose,
                              const Eigen::Vector3d& camera_point);

}  // namespace cleanmap::perception

// Dirt on the floor as novelty, the FLOBOT detector: the colour image in Lab, blurred, gradient
// magnitude per channel; blocks of 16 x 16 pixels (step 8) lying almost wholly on the floor; per
// block and channel the mean and standard deviation of the gradient magnitude; one Gaussian
// mixture per channel (OpenCV ml::EM) learnt from this frame's blocks, on the premise that most of
// the floor is clean; a block's score is its summed negative log-likelihood over the channels, and
// blocks above the threshold are dirt.
#pragma once

#include <vector>

#include "perception/floor/floor_types.h"

namespace cleanmap::perception {

struct DirtDetectorConfig {
  int block_px = 16;
  int step_px = 8;                   // block_px must be a multiple of it
  double min_floor_fraction = 0.97;  // of a block's pixels on the floor
  int components = 3;                // per channel
  double blur_sigma_px = 1.0;
  int training_blocks = 150;  // the mixtures learn from at most this many blocks (spread evenly)
  int em_iterations = 6;
  double threshold = 20.0;  // summed negative log-likelihood above which a block is dirt
  int min_blocks = 40;      // fewer usable blocks: no decision (too little floor in view)
};

struct DirtBlock {
  int x = 0, y = 0;  // top-left pixel
  double score = 0;
  bool dirty = false;
};

struct DirtResult {
  std::vector<DirtBlock> blocks;
  MaskImage mask;                            // floor pixels covered by a dirty block
  Image<float, 1> pixel_score;               // highest score of the blocks covering a floor pixel
  static constexpr float kNoScore = -1e30f;  // pixels no block covers
  bool decided = false;                      // enough floor blocks to learn the mixtures
};

void ValidateDirtDetectorConfig(const DirtDetectorConfig& config);

// `floor` marks the usable floor pixels (255); colour and floor must have the same size.
DirtResult DetectDirt(const ColorImage& color, const MaskImage& floor,
                      const DirtDetectorConfig& config);

}  // namespace cleanmap::perception

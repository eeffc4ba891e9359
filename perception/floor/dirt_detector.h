// Dirt on the floor as novelty against the floor's own appearance (floor_appearance.h): per pixel
// of the half-resolution image, how unlike anything the floor shows it is, smoothed over 3 x 3
// pixels; above `novelty_threshold` it is dirt. Glare is never dirt. With a model carried from
// frame to frame (a mission's), the floor is what the frames before showed; without one, what this
// frame shows. Novel pieces shaped like lines (a joint or grout the model has not met yet) are
// floor, and learnt.
//
// The FLOBOT reference detector stays available (`reference`): the colour image in Lab, blurred,
// gradient magnitude per channel; blocks of 16 x 16 pixels (step 8) lying almost wholly on the
// floor; per block and channel the mean and standard deviation of the gradient magnitude; one
// Gaussian mixture per channel learnt from this frame's blocks; a block's score is its summed
// negative log-likelihood over the channels, and blocks above `threshold` are dirt. It marks grout
// crossings and seams as dirt: they are rare among the blocks of any one frame.
#pragma once

#include <vector>

#include "perception/floor/floor_appearance.h"
#include "perception/floor/floor_types.h"

namespace cleanmap::perception {

struct DirtDetectorConfig {
  bool reference = false;  // the FLOBOT block-gradient detector instead of the appearance model
  FloorAppearanceConfig appearance;
  double novelty_threshold = 8.0;  // on the 3 x 3 mean of the pixels' novelty
  int min_floor_pixels = 3000;     // full-resolution floor pixels needed to decide anything
  // Novel pieces shaped like a line (half-resolution pixels: at least this long, at most this
  // wide on average) are floor the model had not met, grout or a joint, not dirt: the model
  // learns them.
  int line_min_length_px = 40;
  double line_max_width_px = 6.5;
  // A joint far away or in a shadow is novel only in dashes, each too short for a line; the
  // pixels between them are nearly as novel. Pixels over line_support_threshold join the dashes
  // into the joint: a thin, elongated novel piece (at most dash_max_width_px wide, twice as long
  // as wide) inside a line-shaped piece of those pixels is the joint too.
  double line_support_threshold = 6.0;
  double dash_max_width_px = 3.0;
  // The reference detector:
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

// The appearance detector reports 8 x 8 pixel cells as blocks; the reference, its own blocks.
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
  bool decided = false;                      // enough floor to learn what the floor looks like
  int glare_pixels = 0;                      // floor pixels left out as glare
};

void ValidateDirtDetectorConfig(const DirtDetectorConfig& config);

// `floor` marks the usable floor pixels (255); colour and floor must have the same size.
// `memory` (may be null) is the floor model carried between frames: it is used and updated; it
// must have been made with config.appearance.
DirtResult DetectDirt(const ColorImage& color, const MaskImage& floor,
                      const DirtDetectorConfig& config, FloorAppearanceModel* memory = nullptr);

// The reference detector alone (what DetectDirt runs when config.reference is set).
DirtResult DetectDirtReference(const ColorImage& color, const MaskImage& floor,
                               const DirtDetectorConfig& config);

}  // namespace cleanmap::perception

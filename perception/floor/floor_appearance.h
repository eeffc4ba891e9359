// What the floor looks like, learnt from the frames themselves: the per-site floor-appearance
// model that tells dirt from the floor's own pattern.
//
// Features per pixel of the half-resolution image (2 x 2 means): lightness relative to its
// neighbourhood (log intensity minus its local mean over the floor), and chromaticity (r and g of
// rgb / (r + g + b)). So grout, seams, tile tones, veins and grain are colours the floor has
// everywhere: one mixture component each, and a grout crossing is grout, not novelty (the block
// gradient statistics of the reference detector made every crossing an outlier). A shadow scales
// intensity alone: its chromaticity is the floor's and its relative lightness is near zero away
// from its rim. A lamp's reflection saturates the camera: those pixels (and a rim around them)
// are glare, never scored, never learnt.
//
// The model is a diagonal Gaussian mixture over these features. It starts from one frame: the
// mixture of all its pixels, less the components that sit in one part of the view only (dirt is
// a few patches, the floor's pattern is everywhere); then it learns only from pixels it
// already calls floor, blending them into what earlier frames taught with a forgetting time of
// `memory_frames`. Dirt is met in a frame or two, the floor in all of them, so dirt never becomes
// part of the floor; a floor that changes (another hall, other tiles) makes most of the view novel
// and the model starts again from that frame.
#pragma once

#include <vector>

#include "perception/floor/diagonal_gmm.h"
#include "perception/floor/floor_types.h"

namespace cleanmap::perception {

struct FloorAppearanceConfig {
  int window_px = 15;           // half-resolution pixels: the local lightness reference
  double chroma_scale = 8.0;    // chromaticity in the features, against log intensity
  double texture_scale = 1.0;   // sqrt of the log-intensity gradient, likewise
  int glare_level = 245;        // any channel at or above this is glare
  int glare_margin_px = 2;      // half-resolution pixels around glare, also glare
  int training_samples = 1500;  // pixels spread over the view, per frame
  DiagonalGmmConfig mixture{8, 8, 2.5e-4};
  double memory_frames = 20;       // what a frame taught fades with this time constant
  double learn_below_nats = 7.0;   // a pixel teaches the model only if its novelty is under this
  double relearn_fraction = 0.35;  // more of the view novel than this: the floor changed
  // Learning from one frame, a component is the floor's only if it is spread over the view: found
  // in at least this share of the view's 6 x 4 regions (grout, tones and grain are everywhere; a
  // spill or crumbs are in one or two regions).
  double floor_spread = 0.3;
};

void ValidateFloorAppearanceConfig(const FloorAppearanceConfig& config);

inline constexpr int kAppearanceDims = 4;

// Half-resolution features of the floor pixels (a 2 x 2 block wholly on the floor).
struct AppearanceFeatures {
  int width = 0, height = 0;
  std::vector<float> values;    // kAppearanceDims per pixel
  std::vector<uint8_t> usable;  // 1: floor and not glare
  std::vector<uint8_t> glare;   // 1: floor but glare
  const float* At(size_t pixel) const { return &values[pixel * kAppearanceDims]; }
};

AppearanceFeatures ComputeAppearanceFeatures(const ColorImage& color, const MaskImage& floor,
                                             const FloorAppearanceConfig& config);

class FloorAppearanceModel {
 public:
  explicit FloorAppearanceModel(FloorAppearanceConfig config = {});

  // Per half-resolution pixel: its novelty, the floor mixture's Surprise (diagonal_gmm.h: half the
  // squared Mahalanobis distance to the nearest component, plus -log of that component's weight);
  // 0 where not usable.
  std::vector<float> Score(const AppearanceFeatures& features) const;
  // Score, after learning from this frame alone if the model knows nothing yet or most of the
  // view is novel (another floor).
  std::vector<float> Novelty(const AppearanceFeatures& features);
  // Learns from the pixels the detector called floor: those under learn_below_nats, blended into
  // what earlier frames taught; and `pattern` (may be empty) marks novel pixels that are the
  // floor's own pattern by their shape (a joint the model had not met): they become a component.
  void Learn(const AppearanceFeatures& features, const std::vector<float>& novelty,
             const std::vector<uint8_t>& pattern);

  bool empty() const { return model_.empty(); }
  int frames_learnt() const { return frames_; }
  int restarts() const { return restarts_; }
  const DiagonalGmm& mixture() const { return model_; }
  const FloorAppearanceConfig& config() const { return config_; }

 private:
  std::vector<double> Samples(const AppearanceFeatures& f, const std::vector<float>* novelty) const;
  void Restart(const AppearanceFeatures& f);
  void KeepSpreadComponents(const AppearanceFeatures& f);
  void AddPatternComponent(const AppearanceFeatures& f, const std::vector<uint8_t>& pattern,
                           size_t frame_samples);
  static constexpr int kPatternComponents = 4;  // room for patterns learnt by shape

  FloorAppearanceConfig config_;
  DiagonalGmm model_;
  GmmStatistics memory_;
  int frames_ = 0, restarts_ = 0;
};

}  // namespace cleanmap::perception

// Dirt detection on the generated floor set (sim/floor_render.h GeneratedFloor): per kind of floor,
// the pixel AUC, recall and false-positive rate of the decision, for
//   - "mission": the appearance detector as a mission runs it, its floor model carried over the
//     three frames the robot took on its way to this one (0.35 m apart);
//   - "single": the appearance detector on this frame alone;
//   - "reference": the FLOBOT block-gradient detector.
// Seeds 1-20 are the ones the detector was tuned on; the default 1001-1020 were kept aside.
//   build/bench/dirt_accuracy [--seeds FIRST-LAST]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "perception/floor/dirt_eval.h"
#include "perception/floor/floor_pipeline.h"
#include "sim/floor_render.h"

namespace cleanmap {
namespace {

enum class Mode { kMission, kSingle, kReference };

perception::FloorFrameResult Detect(const sim::FloorSceneConfig& scene,
                                    const perception::FloorFrame& frame, Mode mode) {
  perception::FloorPipelineConfig config = scene.camera;
  config.dirt.reference = mode == Mode::kReference;
  if (mode != Mode::kMission) return perception::ProcessFloorFrame(frame, config);
  perception::FloorAppearanceModel memory(config.dirt.appearance);
  for (int back = 3; back >= 1; --back) {
    sim::FloorSceneConfig before = scene;
    before.pose.x -= 0.35 * back * std::cos(scene.pose.yaw);
    before.pose.y -= 0.35 * back * std::sin(scene.pose.yaw);
    before.seed = scene.seed * 13u + static_cast<unsigned>(back);
    perception::ProcessFloorFrame(sim::RenderFloorScene(before).frame, config, &memory);
  }
  return perception::ProcessFloorFrame(frame, config, &memory);
}

void Run(unsigned first, unsigned last) {
  std::printf("seeds %u-%u\n%-18s %-10s %6s %7s %7s %9s\n", first, last, "floor", "detector", "AUC",
              "recall", "FPR", "recall@1%");
  const char* names[] = {"mission", "single", "reference"};
  for (sim::FloorKind kind : sim::kFloorKinds) {
    for (Mode mode : {Mode::kMission, Mode::kSingle, Mode::kReference}) {
      perception::DirtEvaluation eval;
      for (unsigned seed = first; seed <= last; ++seed) {
        const sim::FloorSceneConfig scene = sim::GeneratedFloor(kind, seed);
        const auto truth = sim::RenderFloorScene(scene);
        const auto r = Detect(scene, truth.frame, mode);
        eval.Add(r.dirt.pixel_score, truth.dirt_truth, r.dirt.mask, r.segmentation.floor);
      }
      double at_one_percent = 0;  // the best recall any threshold gives at <= 1 % FPR
      for (const auto& p : eval.Roc(400)) {
        if (p.fpr <= 0.01) at_one_percent = std::max(at_one_percent, p.tpr);
      }
      std::printf("%-18s %-10s %6.3f %7.3f %6.2f%% %9.3f\n", sim::FloorKindName(kind),
                  names[static_cast<int>(mode)], eval.Auc(), eval.Recall(),
                  100 * eval.FalsePositiveRate(), at_one_percent);
    }
  }
}

}  // namespace
}  // namespace cleanmap

int main(int argc, char** argv) {
  unsigned first = 1001, last = 1020;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--seeds") == 0 &&
        std::sscanf(argv[i + 1], "%u-%u", &first, &last) != 2) {
      std::fprintf(stderr, "--seeds FIRST-LAST\n");
      return 2;
    }
  }
  cleanmap::Run(first, last);
  return 0;
}

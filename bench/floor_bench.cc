// The floor RGB-D pipeline on generated 640x480 frames: time per frame for the whole pipeline
// (floor model, objects, dirt, projection into map cells) and each stage; the pixel-level AUC
// and IoU of dirt detection over a set of generated floors (bench/dirt_accuracy scores the
// detector on the generated floor kinds).
#include <benchmark/benchmark.h>

#include "common/heap_tuning.h"
#include "perception/floor/dirt_eval.h"
#include "perception/floor/floor_pipeline.h"
#include "tests/testing/floor_scene.h"

namespace cleanmap {
namespace {

const testing::FloorSceneFrame& Scene() {
  static const testing::FloorSceneFrame scene =
      testing::RenderFloorScene(testing::StandardFloorScene());
  return scene;
}

// As a mission runs it: the site's floor model carried from frame to frame.
void BM_FloorFrame640x480(benchmark::State& state) {
  const auto& scene = Scene();
  const auto config = testing::DefaultFloorCamera();
  perception::FloorAppearanceModel model(config.dirt.appearance);
  for (auto _ : state) {
    benchmark::DoNotOptimize(perception::ProcessFloorFrame(scene.frame, config, &model));
  }
}
BENCHMARK(BM_FloorFrame640x480)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->ComputeStatistics("median_of_5", [](const std::vector<double>& v) {
      std::vector<double> s = v;
      std::sort(s.begin(), s.end());
      return s[s.size() / 2];
    });

void BM_FloorModel(benchmark::State& state) {
  const auto& scene = Scene();
  const auto config = testing::DefaultFloorCamera();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        perception::FitFloor(scene.frame.depth, config.intrinsics, {}, config.floor));
  }
}
BENCHMARK(BM_FloorModel)->Unit(benchmark::kMillisecond);

// The scene's floor pixels, as the pipeline hands them to the dirt detector.
const perception::MaskImage& SceneFloor() {
  static const perception::MaskImage floor = [] {
    const auto config = testing::DefaultFloorCamera();
    const auto& depth = Scene().frame.depth;
    const auto model = perception::FitFloor(depth, config.intrinsics, {}, config.floor);
    return perception::SegmentFloor(depth, config.intrinsics, model, {}, config.floor.noise,
                                    config.objects)
        .floor;
  }();
  return floor;
}

// reference: the FLOBOT detector; carried: the site's floor model from frame to frame, as in a
// mission; otherwise a frame alone (the stateless route, detect-floor), learnt from itself.
void RunDirtDetector(benchmark::State& state, bool reference, bool carried) {
  auto config = testing::DefaultFloorCamera();
  config.dirt.reference = reference;
  perception::FloorAppearanceModel floor_look(config.dirt.appearance);
  for (auto _ : state) {
    benchmark::DoNotOptimize(perception::DetectDirt(Scene().frame.color, SceneFloor(), config.dirt,
                                                    carried ? &floor_look : nullptr));
  }
}
void BM_DirtDetector(benchmark::State& state) { RunDirtDetector(state, false, true); }
void BM_DirtDetectorFrameAlone(benchmark::State& state) { RunDirtDetector(state, false, false); }
void BM_DirtDetectorReference(benchmark::State& state) { RunDirtDetector(state, true, false); }
BENCHMARK(BM_DirtDetector)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DirtDetectorFrameAlone)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DirtDetectorReference)->Unit(benchmark::kMillisecond);

// AUC over 12 generated floors (spills, crumbs, lamp reflections, shadows, objects).
void BM_DirtAucOnGeneratedSet(benchmark::State& state) {
  perception::DirtEvaluation eval;
  for (auto _ : state) {
    for (unsigned seed = 1; seed <= 12; ++seed) {
      testing::FloorSceneConfig s = testing::StandardFloorScene(seed);
      s.pose = {0.03 * seed, 0.02 * static_cast<double>(seed % 3),
                0.05 * static_cast<double>(seed % 4)};
      s.highlights = {Eigen::Vector3d(120.0 + 37.0 * seed, 150.0 + 23.0 * seed, 40)};
      const auto scene = testing::RenderFloorScene(s);
      const auto r = perception::ProcessFloorFrame(scene.frame, s.camera);
      eval.Add(r.dirt.pixel_score, scene.dirt_truth, r.dirt.mask, r.segmentation.floor);
    }
  }
  state.counters["AUC"] = eval.Auc();
  state.counters["IoU"] = eval.Iou();
  state.counters["dirt_px"] = static_cast<double>(eval.positives());
}
BENCHMARK(BM_DirtAucOnGeneratedSet)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace cleanmap

int main(int argc, char** argv) {
  cleanmap::KeepFreedMemoryForReuse();  // as the server does (common/heap_tuning.h)
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

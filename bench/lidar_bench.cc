// Time per frame of the 3D-lidar human detector (pass-through, ring clustering, volume filter,
// features, SVM) on a generated 28,800-ray VLP-16 frame and on the real 69k-point scan, next to
// two PCL baselines on the same clouds: the reference FLOBOT scheme (14 rings, a kd-tree
// EuclideanClusterExtraction per ring) and a plain single-tolerance EuclideanClusterExtraction.
// Target (issue 4): <= 10 ms per VLP-16 frame on one core, and faster than the baseline.
// Run from the project root (the model is read from data/models/).
#include <benchmark/benchmark.h>

#include "perception/lidar/cloud_io.h"
#include "perception/lidar/human_detector.h"
#include "tests/testing/pcl_reference_clustering.h"
#include "tests/testing/vlp16_scene.h"

namespace cleanmap::perception {
namespace {

const LidarCloud& Frame(int which) {
  static const LidarCloud vlp16 = testing::RenderVlp16(testing::SupermarketScene());
  static const LidarCloud scan =
      ReadCloudFile("../shared/data/pointclouds/fast_gicp/251370668.pcd");
  return which == 0 ? vlp16 : scan;
}

const char* FrameName(int which) { return which == 0 ? "vlp16_generated" : "real_69k_scan"; }

const HumanDetector& Detector() {
  static const HumanDetector detector{HumanDetectorConfig{}};
  return detector;
}

// Features and SVM on the clusters that pass the volume filter, as the detector does.
size_t Classify(const LidarCloud& cloud, std::vector<ClusterIndices>& clusters) {
  static const HumanDetectorConfig config;
  static const SvmClassifier svm(config.model_path, config.range_path, FeatureCount(config.layout));
  size_t people = 0;
  for (const auto& c : clusters) {
    if (!PassesVolumeFilter(cloud, c, BoundingBox(cloud, c), config.volume)) continue;
    people += svm.PersonProbability(ComputeClusterFeatures(cloud, c, config.layout)) >= 0.7;
  }
  return people;
}

void BM_CleanmapDetector(benchmark::State& state) {
  const LidarCloud& cloud = Frame(static_cast<int>(state.range(0)));
  size_t people = 0;
  for (auto _ : state) people = Detector().Detect(cloud).size();
  state.SetLabel(FrameName(static_cast<int>(state.range(0))));
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["people"] = static_cast<double>(people);
}

void BM_PclReferenceRings(benchmark::State& state) {
  const LidarCloud& cloud = Frame(static_cast<int>(state.range(0)));
  const RingClusteringConfig config;
  size_t people = 0;
  for (auto _ : state) {
    const auto pcl_cloud = testing::ToPcl(cloud);
    std::vector<std::vector<int>> rings(config.ring_widths.size());
    for (size_t k = 0; k < cloud.size(); ++k) {
      const auto& p = cloud[k];
      if (p.z < config.z_min || p.z > config.z_max) continue;
      const float d2 = p.x * p.x + p.y * p.y + p.z * p.z;
      float range = 0;
      for (size_t r = 0; r < rings.size(); ++r) {
        const float outer = range + config.ring_widths[r];
        if (d2 > range * range && d2 <= outer * outer) {
          rings[r].push_back(static_cast<int>(k));
          break;
        }
        range = outer;
      }
    }
    std::vector<ClusterIndices> clusters;
    for (size_t r = 0; r < rings.size(); ++r) {
      if (rings[r].size() <= 5) continue;
      for (auto& c : testing::PclEuclideanClusters(pcl_cloud, rings[r],
                                                   0.1f * static_cast<float>(r + 1), 5, 30000)) {
        clusters.push_back(std::move(c));
      }
    }
    people = Classify(cloud, clusters);
  }
  state.SetLabel(FrameName(static_cast<int>(state.range(0))));
  state.counters["people"] = static_cast<double>(people);
}

void BM_PclSingleTolerance(benchmark::State& state) {
  const LidarCloud& cloud = Frame(static_cast<int>(state.range(0)));
  size_t people = 0;
  for (auto _ : state) {
    const auto pcl_cloud = testing::ToPcl(cloud);
    std::vector<int> kept;
    for (size_t k = 0; k < cloud.size(); ++k) {
      if (cloud[k].z >= -0.8f && cloud[k].z <= 2.0f) kept.push_back(static_cast<int>(k));
    }
    auto clusters = testing::PclEuclideanClusters(pcl_cloud, kept, 0.3f, 5, 30000);
    people = Classify(cloud, clusters);
  }
  state.SetLabel(FrameName(static_cast<int>(state.range(0))));
  state.counters["people"] = static_cast<double>(people);
}

BENCHMARK(BM_CleanmapDetector)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_PclReferenceRings)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_PclSingleTolerance)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace cleanmap::perception

BENCHMARK_MAIN();

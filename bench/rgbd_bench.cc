// The forward RGB-D camera's leg detector on a real 640x480 Kinect frame (PCL's five_people
// cloud: five people walking away 2-3 m off): time per frame, the whole detector and its first
// stages. Run from the project root: build/bench/rgbd_bench.
#include <benchmark/benchmark.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cstdio>
#include <cstdlib>

#include "perception/rgbd/leg_detector.h"

namespace cleanmap {
namespace {

const std::vector<perception::ColouredPoint>& Frame() {
  static const std::vector<perception::ColouredPoint> points = [] {
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    if (pcl::io::loadPCDFile("../shared/data/pointclouds/pcl/five_people.pcd", cloud) != 0) {
      std::fprintf(stderr, "rgbd_bench: run from the project root (../shared/data)\n");
      std::exit(1);
    }
    std::vector<perception::ColouredPoint> out;
    for (const auto& q : cloud) out.push_back({q.x, q.y, q.z, q.r, q.g, q.b});
    return out;
  }();
  return points;
}

void BM_RgbdLegs640x480(benchmark::State& state) {
  const perception::RgbdLegConfig config;
  size_t legs = 0;
  for (auto _ : state) legs = perception::DetectRgbdLegs(Frame(), config).legs.size();
  state.counters["legs"] = static_cast<double>(legs);
}
BENCHMARK(BM_RgbdLegs640x480)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace cleanmap

BENCHMARK_MAIN();

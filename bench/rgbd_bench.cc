// The forward RGB-D camera's two people detectors on a real 640x480 Kinect frame (PCL's
// five_people cloud: five people walking away 2-3 m off): time per frame of the leg detector
// (target 10 ms) and of the upper-body detector (target 15 ms). Run from the project root:
// taskset -c 1 build/bench/rgbd_bench.
#include <benchmark/benchmark.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "perception/rgbd/leg_detector.h"
#include "perception/rgbd/upper_body_detector.h"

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

// The same frame as the depth image it came from (PCL's Kinect clouds use the default
// intrinsics, 525 px and the image centre).
const perception::DepthImage& Depth() {
  static const perception::DepthImage depth = [] {
    perception::DepthImage image(640, 480);
    for (size_t i = 0; i < Frame().size(); ++i) {
      const float z = Frame()[i].z;
      if (std::isfinite(z) && z > 0) {
        image.data[i] = static_cast<uint16_t>(std::lround(z * 1000));
      }
    }
    return image;
  }();
  return depth;
}

void BM_UpperBodies640x480(benchmark::State& state) {
  const perception::DepthTemplate upper_body =
      perception::ReadUpperBodyTemplate("../shared/data/rgbd/upper_body_template.yaml");
  const perception::UpperBodyConfig config;
  const perception::CameraIntrinsics intrinsics;
  size_t found = 0;
  for (auto _ : state) {
    found =
        perception::DetectUpperBodies(Depth(), intrinsics, upper_body, config).detections.size();
  }
  state.counters["upper_bodies"] = static_cast<double>(found);
}
BENCHMARK(BM_UpperBodies640x480)->Unit(benchmark::kMillisecond)->MinTime(2.0);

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

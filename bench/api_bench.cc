// Rendering an uncached heatmap PNG of a 500 x 500-cell layer (100 m x 100 m at 0.2 m), the
// work behind the first request for a slot after new data. Target (issue 3): <= 10 ms.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "api/heatmap_png.h"

namespace cleanmap::api {
namespace {

// Smooth presence-like values with walkways, some unknown cells, like a real slot layer.
maps::TiledLayer PresenceLike(int side) {
  maps::TiledLayer layer(std::nan(""));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(0.0, 0.01);
  for (int j = 0; j < side; ++j) {
    for (int i = 0; i < side; ++i) {
      if ((i / 40 + j / 40) % 7 == 3) continue;  // unobserved patches
      const double walkway = std::exp(-std::pow((i % 100) - 50, 2) / 200.0);
      layer.At({i - side / 2, j - side / 2}) = 0.2 * walkway + noise(rng);
    }
  }
  return layer;
}

void BM_RenderUncachedHeatmap(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const maps::TiledLayer layer = PresenceLike(side);
  const geometry::GridGeometry geometry(0.2);
  size_t bytes = 0;
  for (auto _ : state) {
    const Heatmap map = RenderHeatmap(layer, geometry);
    bytes = map.png.size();
    benchmark::DoNotOptimize(map.png.data());
  }
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_RenderUncachedHeatmap)->Arg(500)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cleanmap::api

BENCHMARK_MAIN();

#!/usr/bin/env bash
# Builds and runs the benchmarks on one core, writing JSON results to build/bench-results/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" --bench
"$root/scripts/build.sh"
build=${CLEANMAP_BUILD_DIR:-$root/build}
results="$build/bench-results"
mkdir -p "$results"
cd "$root"
for bench in "$build"/bench/*_bench; do
  name=$(basename "$bench")
  taskset -c 0 "$bench" --benchmark_out="$results/$name.json" --benchmark_out_format=json "$@"
done
OUT="$results/http.json" "$root/bench/http_bench.sh"
"$root/bench/replay_bench.sh" | tee "$results/replay.txt"
echo "results in $results"

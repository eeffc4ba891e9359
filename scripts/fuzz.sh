#!/usr/bin/env bash
# Longer fuzzing runs by hand: builds the fuzzers (clang, ASan + UBSan) and runs each for SECONDS
# (default 600).   scripts/fuzz.sh [SECONDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-600}
build="${CLEANMAP_BUILD_DIR:-$root/build}/fuzz"
CC=clang CXX=clang++ cmake -S "$root/fuzz" -B "$build" -G Ninja >/dev/null
cmake --build "$build" -j "${CLEANMAP_JOBS:-2}"
for target in fuzz_time_strings fuzz_json_bodies fuzz_stored_blobs fuzz_csv_imports \
  fuzz_clouds fuzz_images fuzz_frame_uploads fuzz_mission_logs; do
  "$root/fuzz/run_fuzzer.sh" "$build/$target" "$seconds"
done

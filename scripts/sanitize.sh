#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer and UndefinedBehaviorSanitizer, in
# build-sanitize/ (a separate tree: every object differs). Slower than scripts/test.sh; run it
# before a release or after touching parsers.   scripts/sanitize.sh [ctest options]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${CLEANMAP_SANITIZE_DIR:-$root/build-sanitize}
"$root/scripts/install-deps.sh" --browser
if [[ ! -d "$root/tests/web/node_modules/playwright-core" ]]; then
  (cd "$root/tests/web" && npm install --no-audit --no-fund --silent)
fi
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache} CCACHE_BASEDIR=$root CCACHE_NOHASHDIR=1
if [[ ! -f "$build_dir/build.ninja" ]]; then
  cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCLEANMAP_SANITIZE=ON -DCLEANMAP_BUILD_FUZZERS=OFF -DCLEANMAP_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build_dir" -j "${CLEANMAP_JOBS:-2}"
# Leaks are reported at exit; a sanitizer report fails the test that caused it.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$build_dir"
ctest -j "${CLEANMAP_JOBS:-2}" --output-on-failure --timeout 1200 "$@"

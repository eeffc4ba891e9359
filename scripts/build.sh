#!/usr/bin/env bash
# Configures and builds cleanmap into build/ (Ninja, ccache, -j2 by default).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${CLEANMAP_BUILD_DIR:-$root/build}
jobs=${CLEANMAP_JOBS:-2}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
# Paths under the checkout are hashed relative to it, so another clone (CI's) reuses the cache.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root}
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}  # -g builds would otherwise hash the folder too
if [[ ! -f "$build_dir/build.ninja" ]]; then
  cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=${CLEANMAP_BUILD_TYPE:-RelWithDebInfo} >/dev/null
fi
cmake --build "$build_dir" -j "$jobs" "$@"

#!/usr/bin/env bash
# Configures and builds cleanmap into build/ (Ninja, ccache, -j2 by default).
# CLEANMAP_BUILD_DIR picks another tree; CLEANMAP_CMAKE_ARGS adds options when it is configured.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${CLEANMAP_BUILD_DIR:-$root/build}
jobs=${CLEANMAP_JOBS:-2}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
# Paths under the checkout are hashed relative to it, so another clone (CI's) reuses the cache.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root}
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}  # -g builds would otherwise hash the folder too
export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-12G}     # room for the plain and the sanitized tree
# -Werror changes no object file: a tree built without it shares the cache with one built with it.
export CCACHE_IGNOREOPTIONS=${CCACHE_IGNOREOPTIONS:--Werror}
# Configured when new, and again when asked for other options than last time.
options="-DCMAKE_BUILD_TYPE=${CLEANMAP_BUILD_TYPE:-RelWithDebInfo} ${CLEANMAP_CMAKE_ARGS:-}"
if [[ ! -f "$build_dir/build.ninja" || "$(cat "$build_dir/.cleanmap-options" 2>/dev/null)" != "$options" ]]; then
  # shellcheck disable=SC2086  # the options are words
  cmake -S "$root" -B "$build_dir" -G Ninja $options >/dev/null
  echo "$options" >"$build_dir/.cleanmap-options"
fi
cmake --build "$build_dir" -j "$jobs" "$@"

#!/usr/bin/env bash
# The README's test command: installs what is missing, builds cleanmap with AddressSanitizer and
# UndefinedBehaviorSanitizer into build-sanitize/ and runs every test through CTest there, so a
# memory error, leak or undefined behaviour anywhere in the suite fails the test that hit it.
# The fuzzers (fuzz/, clang) run in the same CTest run, and so do the map-store suites' copies on
# PostgreSQL (postgres.*): CTest's "postgres" fixture starts and removes a throwaway cluster
# (scripts/pg-cluster.sh). Benchmarks are not built here: their figures come from the plain build
# (scripts/bench.sh).
#   scripts/test.sh [ctest options]
#   CLEANMAP_SANITIZE=0 scripts/test.sh   the same tests on the plain build/ tree (faster)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" --test
# playwright-core drives Debian's chromium in the tablet page's browser test (tests/web).
# ajv, ajv-formats, yaml and the OpenAPI validator check the API against its spec (contract.mjs).
# npm runs whenever a dependency of package.json is missing from node_modules.
if ! (cd "$root/tests/web" && node -e '
  const deps = Object.keys(require("./package.json").dependencies);
  process.exit(deps.every((d) => require("fs").existsSync("node_modules/" + d)) ? 0 : 1);'); then
  (cd "$root/tests/web" && npm install --no-audit --no-fund --silent)
fi
# The rules are gated: a file clang-format would change, or any compiler warning in the project's
# own code (-Werror), fails the run before a test starts.
"$root/scripts/check-format.sh"
# ...and so is a project function over 80 lines (scripts/long-functions.py lists them).
if ! python3 "$root/scripts/long-functions.py" >/dev/null; then
  python3 "$root/scripts/long-functions.py" >&2
  exit 1
fi
if [[ ${CLEANMAP_SANITIZE:-1} != 0 ]]; then
  export CLEANMAP_BUILD_DIR=${CLEANMAP_SANITIZE_DIR:-$root/build-sanitize}
  export CLEANMAP_CMAKE_ARGS="-DCLEANMAP_SANITIZE=ON -DCLEANMAP_BUILD_BENCH=OFF -DCLEANMAP_WERROR=ON"
  # Leaks are reported when each process exits; any report fails the test that caused it.
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
else
  export CLEANMAP_CMAKE_ARGS="-DCLEANMAP_WERROR=ON"
fi
# A full disk shows up as a linker error deep in the build; say so plainly before it starts.
mkdir -p "${CLEANMAP_BUILD_DIR:-$root/build}"
free_kb=$(df -Pk "${CLEANMAP_BUILD_DIR:-$root/build}" | awk 'NR == 2 { print $4 }')
if ((free_kb < 4 * 1024 * 1024)); then
  echo "test.sh: only $((free_kb / 1024)) MiB free for ${CLEANMAP_BUILD_DIR:-$root/build};" \
    "the sanitized build and its test data need about 4 GiB" >&2
fi
"$root/scripts/build.sh"
cd "${CLEANMAP_BUILD_DIR:-$root/build}"
ctest -j "${CLEANMAP_JOBS:-2}" --output-on-failure --no-tests=error "$@"

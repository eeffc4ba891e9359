#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, and runs every test through CTest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh" --browser
# playwright-core drives Debian's chromium in the tablet page's browser test (tests/web).
if [[ ! -d "$root/tests/web/node_modules/playwright-core" ]]; then
  (cd "$root/tests/web" && npm install --no-audit --no-fund --silent)
fi
"$root/scripts/build.sh"
cd "${CLEANMAP_BUILD_DIR:-$root/build}"
ctest -j "${CLEANMAP_JOBS:-2}" --output-on-failure --no-tests=error "$@"

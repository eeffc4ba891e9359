#!/usr/bin/env bash
# Fails, naming the files, when clang-format (the project's .clang-format) would change any C++
# source under version control. `scripts/check-format.sh --fix` formats them in place.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
mapfile -t files < <(git ls-files '*.cc' '*.h' | grep -v '^tests/web/node_modules/')
if [[ ${1:-} == --fix ]]; then
  clang-format -i "${files[@]}"
  exit 0
fi
if ! clang-format --dry-run --Werror "${files[@]}" 2>/tmp/cleanmap-format.$$; then
  grep -o '^[^:]*' /tmp/cleanmap-format.$$ | sort -u | sed 's/^/check-format: not formatted: /' >&2
  rm -f /tmp/cleanmap-format.$$
  echo "check-format: run scripts/check-format.sh --fix" >&2
  exit 1
fi
rm -f /tmp/cleanmap-format.$$

#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time on a scratch copy of its committed seed corpus
# (fuzz/corpus/TARGET), so new inputs never land in the repository. A crash, leak or sanitizer
# report fails the run and leaves the reproducer in the scratch folder, whose path is printed.
#   fuzz/run_fuzzer.sh BINARY SECONDS
set -euo pipefail
binary=$1
seconds=$2
name=$(basename "$binary")
seeds="$(cd "$(dirname "$0")" && pwd)/corpus/$name"
scratch=$(mktemp -d "${TMPDIR:-/tmp}/cleanmap-$name.XXXXXX")
mkdir -p "$scratch/corpus"
cd "$scratch"
echo "fuzzing $name for ${seconds}s in $scratch"
"$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$scratch/" "$scratch/corpus" "$seeds" 2>&1 | tail -n 25
status=${PIPESTATUS[0]}
if [[ $status -eq 0 ]]; then rm -rf "$scratch"; fi
exit "$status"

#!/usr/bin/env bash
# Where replay spends its time: the same 5-minute supermarket mission as replay_bench.sh, replayed
# under `perf record` (software cpu-clock samples, so it works where hardware counters are not
# exposed), then the top entries by self time over all threads. Needs linux-perf
# (scripts/install-deps.sh --bench) and a plain build (scripts/build.sh).
#   bench/replay_profile.sh [ENTRIES]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${CLEANMAP_BUILD_DIR:-$root/build}
entries=${1:-15}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$root"
"$build/server/cleanmap" sim --site supermarket --days 1 --mission-hours 13 --mission-minutes 5 \
  --lidar-hz 10 --scan-hz 10 --floor-hz 1 --seed 3 --out "$work/logs" >/dev/null
perf record -q -e cpu-clock -F 997 -o "$work/perf.data" -- \
  "$build/server/cleanmap" replay --db "$work/map.db" "$work"/logs/* >"$work/replay.json" 2>/dev/null
python3 - "$work/replay.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["missions"][0]
print(f"replay under perf: {m['real_time_factor']:.1f}x real time "
      f"({m['wall_seconds']:.1f} s for {m['mission_seconds']:.0f} s of mission)")
PY
perf report -i "$work/perf.data" --no-children --sort dso,symbol --percent-limit 0.5 --stdio 2>/dev/null |
  grep -v '^#' | grep -v '^$' | head -n "$entries"

#!/usr/bin/env bash
# Instructions to replay a 1-minute supermarket mission (VLP-16 at 10 Hz, 0.2 degree steps; 2D
# laser at 10 Hz; floor camera at 1 Hz), counted by valgrind's callgrind. Wall-clock replay
# figures on a shared 2-core machine swing by 10-20 % from run to run; instruction counts do
# not, so this is how to tell whether a change made replay slower.
#   bench/replay_instructions.sh [BUILD_DIR...]   (default: $CLEANMAP_BUILD_DIR or build/)
# With several build trees (another checkout's, say) each is counted on the same mission.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
builds=("$@")
[ ${#builds[@]} -gt 0 ] || builds=("${CLEANMAP_BUILD_DIR:-$root/build}")
command -v valgrind >/dev/null || { echo "needs valgrind: scripts/install-deps.sh --bench" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$root"
"${builds[0]}/server/cleanmap" sim --site supermarket --days 1 --mission-hours 13 \
  --mission-minutes 1 --lidar-hz 10 --scan-hz 10 --floor-hz 1 --seed 3 --out "$work/logs" >/dev/null
for build in "${builds[@]}"; do
  rm -f "$work"/map.db*
  valgrind --tool=callgrind --callgrind-out-file="$work/callgrind.out" \
    "$build/server/cleanmap" replay --db "$work/map.db" "$work"/logs/* >"$work/replay.json" \
    2>"$work/valgrind.txt"
  python3 - "$build" "$work/replay.json" "$work/valgrind.txt" <<'PY'
import json, re, sys
m = json.load(open(sys.argv[2]))["missions"][0]
refs = int(re.search(r"Collected : (\d+)", open(sys.argv[3]).read()).group(1))
print(f"{sys.argv[1]}: {refs / 1e9:.3f} G instructions to replay {m['lidar_frames']} lidar + "
      f"{m['laser_scans']} laser + {m['floor_frames']} floor frames "
      f"({refs / m['lidar_frames'] / 1e6:.1f} M per lidar frame)")
PY
done

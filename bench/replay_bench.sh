#!/usr/bin/env bash
# Replay throughput of the whole pipeline as a multiple of real time, and peak memory: simulates
# a 5-minute supermarket mission with the real sensor rates (VLP-16 at 10 Hz, 0.2 degree steps;
# 2D laser at 10 Hz; floor camera 640x480 at 1 Hz), then replays it on this machine's two cores (detection on one,
# OctoMap ray casting beside it).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${CLEANMAP_BUILD_DIR:-$root/build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$root"
"$build/server/cleanmap" sim --site supermarket --days 1 --mission-hours 13 --mission-minutes 5 \
  --lidar-hz 10 --scan-hz 10 --floor-hz 1 --seed 3 --out "$work/logs" >/dev/null
/usr/bin/time -v "$build/server/cleanmap" replay --db "$work/map.db" "$work"/logs/* \
  >"$work/replay.json" 2>"$work/time.txt"
python3 - "$work/replay.json" "$work/time.txt" <<'PY'
import json, re, sys
m = json.load(open(sys.argv[1]))["missions"][0]
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(sys.argv[2]).read()).group(1))
print(f"replay: {m['lidar_frames']} lidar + {m['laser_scans']} laser + {m['floor_frames']} floor frames of {m['mission_seconds']:.0f} s "
      f"in {m['wall_seconds']:.1f} s = {m['real_time_factor']:.1f}x real time; peak memory {rss / 1024:.0f} MiB")
PY

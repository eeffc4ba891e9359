#!/usr/bin/env bash
# How right the dirt layer is, on missions kept aside for scoring: two 5-minute missions per site
# (floor camera at 1 Hz, 8 spills near the route), replayed and scored against the simulator's
# spills by `cleanmap eval-dirt-map`: cells the median filter left dirty away from every spill, the
# share of the spills the robot saw that the layer has, and the mission report's dirt spots. Each
# mission is printed, then the site's sums.
# The seeds (101, 202, 303 are the people benchmark's kept-aside ones; 404, 505, 606 were added
# for scoring only) are used by no test and no tuning. The dirt detector was tuned on seeds 7, 8,
# 9 and warehouse 11, 12 (bench/dirt_map_accuracy.sh --tuning).
#   bench/dirt_map_accuracy.sh [--tuning] [SITE...]      (default: supermarket warehouse airport)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${CLEANMAP_BUILD_DIR:-$root/build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$root"
declare -A seeds=([supermarket]="101 404" [warehouse]="202 505" [airport]="303 606")
if [ "${1:-}" = "--tuning" ]; then
  seeds=([supermarket]="7" [warehouse]="8 11 12" [airport]="9")
  shift
fi
sites=("$@")
[ ${#sites[@]} -gt 0 ] || sites=(supermarket warehouse airport)
for site in "${sites[@]}"; do
  for seed in ${seeds[$site]}; do
    out="$work/$site-$seed"
    "$build/server/cleanmap" sim --site "$site" --days 1 --mission-hours 12 --mission-minutes 5 \
      --lidar-hz 1 --scan-hz 1 --floor-hz 1 --spills 8 --seed "$seed" --out "$out" >/dev/null
    "$build/server/cleanmap" replay --db "$out.db" ${CLEANMAP_CONFIG:+--config "$CLEANMAP_CONFIG"} \
      "$out"/* >/dev/null 2>&1
    "$build/server/cleanmap" eval-dirt-map --db "$out.db" "$out"/* >"$out.json"
  done
  python3 - "$site" "$work" ${seeds[$site]} <<'PY'
import json, sys
site, work, seeds = sys.argv[1], sys.argv[2], sys.argv[3:]
keys = ["dirty_cells", "cells_observed", "false_dirty_cells", "spills_found", "spills_seen",
        "dirt_spots", "spots_on_spills"]
def line(name, e):
    return (f"{name:<24} {e['dirty_cells']} dirty cells of {e['cells_observed']} observed, "
            f"{e['false_dirty_cells']} away from every spill "
            f"({100 * e['false_dirty_cells'] / max(1, e['cells_observed']):.2f} %); spills found "
            f"{e['spills_found']} of {e['spills_seen']} seen; report: {e['dirt_spots']} dirt "
            f"spots ({e['spots_on_spills']} on spills) for {e['spills_seen']} spills seen "
            f"({e['dirt_spots'] / max(1, e['spills_seen']):.2f} per spill)")
total = {k: 0 for k in keys}
for seed in seeds:
    e = json.load(open(f"{work}/{site}-{seed}.json"))
    print(line(f"{site} seed {seed}", e))
    for k in keys:
        total[k] += e[k]
if len(seeds) > 1:
    print(line(f"{site} (all)", total))
PY
done

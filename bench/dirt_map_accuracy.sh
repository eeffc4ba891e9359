#!/usr/bin/env bash
# How right the dirt layer is, on missions kept aside for scoring: one 5-minute mission per site
# (floor camera at 1 Hz, 8 spills near the route), replayed and scored against the simulator's
# spills by `cleanmap eval-dirt-map`: cells the median filter left dirty away from every spill, the
# share of the spills the robot saw that the layer has, and the mission report's dirt spots.
# The seeds (101, 202, 303) are the people benchmark's kept-aside ones: no test and no tuning
# uses them. The dirt detector was tuned on seeds 7, 8 and 9 (bench/dirt_map_accuracy.sh --tuning).
#   bench/dirt_map_accuracy.sh [--tuning] [SITE...]      (default: supermarket warehouse airport)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${CLEANMAP_BUILD_DIR:-$root/build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$root"
declare -A seed=([supermarket]=101 [warehouse]=202 [airport]=303)
if [ "${1:-}" = "--tuning" ]; then
  seed=([supermarket]=7 [warehouse]=8 [airport]=9)
  shift
fi
sites=("$@")
[ ${#sites[@]} -gt 0 ] || sites=(supermarket warehouse airport)
for site in "${sites[@]}"; do
  "$build/server/cleanmap" sim --site "$site" --days 1 --mission-hours 12 --mission-minutes 5 \
    --lidar-hz 1 --scan-hz 1 --floor-hz 1 --spills 8 --seed "${seed[$site]}" \
    --out "$work/$site" >/dev/null
  "$build/server/cleanmap" replay --db "$work/$site.db" ${CLEANMAP_CONFIG:+--config "$CLEANMAP_CONFIG"} \
    "$work/$site"/* >/dev/null 2>&1
  "$build/server/cleanmap" eval-dirt-map --db "$work/$site.db" "$work/$site"/* >"$work/$site.json"
  python3 - "$site" "${seed[$site]}" "$work/$site.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[3]))
print(f"{sys.argv[1]:<11} seed {sys.argv[2]}: {e['dirty_cells']} dirty cells of "
      f"{e['cells_observed']} observed, {e['false_dirty_cells']} away from every spill "
      f"({100 * e['false_dirty_fraction']:.2f} %); spills found {e['spills_found']} of "
      f"{e['spills_seen']} seen ({e['spill_recall']:.2f}); report: {e['dirt_spots']} dirt spots "
      f"({e['spots_on_spills']} on spills) for {e['spills_seen']} spills seen "
      f"({e['spots_per_spill']:.2f} per spill)")
PY
done

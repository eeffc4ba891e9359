#!/usr/bin/env bash
# Where the forward RGB-D camera's detectors place people, against the simulator's truth, on
# missions of training seeds (never the scoring seeds of bench/people_accuracy.sh): precision,
# recall of the people in view, and the range and bearing errors seen from the camera. The range
# bias is how far in front of a person's centre the camera's surface lies (the detectors'
# centre_behind_m corrects it); the errors' spread is the tracker's polar noise for each detector.
# One 4-minute mission per site at a busy hour, the camera alone at 5 Hz (320 px wide, as the
# people scores run it).
#   bench/rgbd_calibration.sh [SITE...]      (default: supermarket warehouse airport)
# CLEANMAP_CONFIG=FILE scores with a server config file's rgbd section.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${CLEANMAP_BUILD_DIR:-$root/build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$root"
declare -A seed=([supermarket]=11 [warehouse]=22 [airport]=33)
declare -A hours=([supermarket]=17 [warehouse]=10 [airport]=8)
sites=("$@")
[ ${#sites[@]} -gt 0 ] || sites=(supermarket warehouse airport)
logs=()
for site in "${sites[@]}"; do
  "$build/server/cleanmap" sim --site "$site" --days 1 --mission-hours "${hours[$site]}" \
    --mission-minutes 4 --lidar-hz 0 --scan-hz 0 --floor-hz 0 --rgbd-hz 5 --rgbd-width 320 \
    --seed "${seed[$site]}" --out "$work/$site" >/dev/null 2>&1
  logs+=("$work/$site"/*)
done
"$build/server/cleanmap" eval-rgbd ${CLEANMAP_CONFIG:+--config "$CLEANMAP_CONFIG"} "${logs[@]}" \
  >"$work/eval.json"
python3 - "$work/eval.json" "${sites[*]}" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print(f"forward camera on {sys.argv[2]} (training seeds), people within {e['max_range_m']:.0f} m in view:")
for name in ("upper_body", "rgbd_legs"):
    d = e.get(name)
    if not d:
        print(f"  {name:<10} no detections")
        continue
    print(f"  {name:<10} {d['detections']} detections, precision {d['precision']:.2f}, recall "
          f"{d['recall']:.2f} of {d['in_view']}; range error {d['range_bias_m']:+.3f} m "
          f"(std {d['range_std_m']:.3f}), bearing error {d['bearing_bias_rad']:+.4f} rad "
          f"(std {d['bearing_std_rad']:.4f})")
PY

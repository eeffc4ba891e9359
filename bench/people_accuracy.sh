#!/usr/bin/env bash
# How right the people layer is, on missions kept aside for scoring: no test and no tuning uses
# these sites' seeds. One 5-minute mission per site at a busy hour (three in the warehouse, whose
# few people would not score otherwise), the real sensor rates (VLP-16 at 10 Hz, 0.2 degree
# steps; 2D laser at 10 Hz; floor camera at 1 Hz), replayed and scored against the simulator's
# truth by `cleanmap eval-people` (people within 10 m of the lidar and not behind a wall or
# shelf; person-seconds on 1 m blocks; CLEAR-MOT and IDF1 on 0.5 s frames), and the lidar
# detector frame by frame by `cleanmap eval-lidar` (people within 15 m).
#   bench/people_accuracy.sh [SITE...]      (default: supermarket warehouse airport)
# CLEANMAP_CONFIG=FILE replays with a server config file's perception and tracker sections.
# CLEANMAP_RGBD_HZ=N adds the forward RGB-D camera's depth frames at N Hz (default 0: none), so
# the upper-body and RGB-D leg detectors are tracked with the lidar and the laser.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${CLEANMAP_BUILD_DIR:-$root/build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$root"
declare -A seed=([supermarket]=101 [warehouse]=202 [airport]=303)
declare -A hours=([supermarket]=12 [warehouse]=9,11,14 [airport]=12)
sites=("$@")
[ ${#sites[@]} -gt 0 ] || sites=(supermarket warehouse airport)
for site in "${sites[@]}"; do
  "$build/server/cleanmap" sim --site "$site" --days 1 --mission-hours "${hours[$site]}" --mission-minutes 5 \
    --lidar-hz 10 --scan-hz 10 --floor-hz 1 --rgbd-hz "${CLEANMAP_RGBD_HZ:-0}" \
    --seed "${seed[$site]}" --out "$work/$site" >/dev/null
  "$build/server/cleanmap" replay --db "$work/$site.db" ${CLEANMAP_CONFIG:+--config "$CLEANMAP_CONFIG"} \
    "$work/$site"/* >/dev/null 2>&1
  "$build/server/cleanmap" eval-people --db "$work/$site.db" "$work/$site"/* >"$work/$site.json"
  "$build/server/cleanmap" eval-lidar ${CLEANMAP_CONFIG:+--config "$CLEANMAP_CONFIG"} \
    "$work/$site"/* >"$work/$site.lidar.json"
  python3 - "$site" "${seed[$site]}" "$work/$site.json" "$work/$site.lidar.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[3]))
d = json.load(open(sys.argv[4]))
print(f"{sys.argv[1]:<11} seed {sys.argv[2]}: person-seconds {s['replayed_person_seconds']:.0f} of "
      f"{s['visible_person_seconds']:.0f} visible (ratio {s['person_seconds_ratio']:.2f}), "
      f"cosine {s['block_cosine']:.2f}, precision {s['block_precision']:.2f}; "
      f"{s['tracks']} tracks for {s['people_in_sight']} people in sight "
      f"(+{s['tracks_out_of_sight']} only on people out of sight) "
      f"({s['tracks_per_person']:.1f} each; {s['encounters']} encounters, "
      f"{s['tracks_per_encounter']:.1f} tracks each); MOTA {s['mota']:.2f}, IDF1 {s['idf1']:.2f}, "
      f"{s['identity_switches']} ID switches; the report's people met {s['report_people_met']} "
      f"({s['report_people_met'] / max(s['people_in_sight'], 1) - 1:+.0%}); "
      f"{s['behind_people_share']:.0%} of the visible sightings had someone in front")
print(f"{'':<11} lidar within 15 m: candidates for {d['candidate_recall']:.2f} of the people in "
      f"sight, {d['observable_candidate_recall']:.2f} of those the frames show; detections "
      f"precision {d['precision']:.2f}, recall {d['recall']:.2f} "
      f"({d['observable_recall']:.2f} of those shown), F1 {d['f1']:.2f}")
PY
done

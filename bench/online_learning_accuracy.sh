#!/usr/bin/env bash
# Does online learning make the lidar detector better on a site? A simulated supermarket (seed
# 404, kept aside: no test and no tuning uses it), four 3-minute missions at full sensor rates.
# The first three are replayed with online learning on, so the site's classifier is retrained
# from its own trajectories (P-N learning); the fourth is held back and scored frame by frame by
# `cleanmap eval-lidar` with the shipped model and with every version learnt. Once with the
# reference's labelling (every standing 10 s piece of a track a negative), once with the default
# (a track must stand still 30 s before its pieces are negatives), and once more keeping the
# active model's support vectors in each round.
#   bench/online_learning_accuracy.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${CLEANMAP_BUILD_DIR:-$root/build}
cleanmap=$build/server/cleanmap
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$root"
"$cleanmap" sim --site supermarket --days 1 --mission-hours 10,12,14,16 --mission-minutes 3 \
  --lidar-hz 10 --scan-hz 10 --floor-hz 1 --seed 404 --out "$work/logs" >/dev/null
logs=("$work"/logs/*)
held_back=${logs[3]}
score() {  # label, then eval-lidar options
  local label=$1
  shift
  "$cleanmap" eval-lidar "$@" "$held_back" | python3 -c "
import json, sys
d = json.load(sys.stdin)
print(f'{sys.argv[1]:<34} precision {d[\"precision\"]:.3f} recall {d[\"recall\"]:.3f} F1 {d[\"f1\"]:.3f}')
" "$label"
}
score "shipped model"
configs=("reference|0|false" "default|30|false" "default, support vectors kept|30|true")
for entry in "${configs[@]}"; do
  IFS='|' read -r name standing keep <<<"$entry"
  db=$work/learn$standing$keep.db
  echo "{\"online_learning\": {\"enabled\": true, \"static_min_duration_s\": $standing, \
    \"keep_support_vectors\": $keep}}" >"$work/learn.json"
  "$cleanmap" replay --db "$db" --config "$work/learn.json" "${logs[@]:0:3}" >/dev/null 2>&1
  versions=$(sqlite3 "$db" "select version from models where kind = 'lidar-person' order by version")
  for v in $versions; do
    meta=$(sqlite3 "$db" "select json_extract(metadata, '$.holdout_f1') || ' (active ' || \
      json_extract(metadata, '$.previous_holdout_f1') || ')' from models \
      where kind = 'lidar-person' and version = $v")
    echo "$name (static_min_duration_s $standing), version $v: learner's own held-back F1 $meta"
    score "  learnt, version $v" --db "$db" --model-version "$v"
  done
done

#!/usr/bin/env bash
# The README's run command: installs what is missing, builds, seeds a demo database on first run
# (a week of missions with the real UCY zara01 pedestrians) and shows what the map store holds.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" --target cleanmap
cleanmap="${CLEANMAP_BUILD_DIR:-$root/build}/server/cleanmap"
db=${CLEANMAP_DB:-$root/demo/cleanmap.db}
mkdir -p "$(dirname "$db")"
cd "$root"
if ! "$cleanmap" site list --db "$db" | grep -q '^demo,'; then
  "$cleanmap" demo --db "$db"
fi
"$cleanmap" site list --db "$db"
out=$(dirname "$db")
"$cleanmap" heatmap --db "$db" --site demo --layer presence --slot sat-12 --scale 4 --out "$out/presence-sat-12.png"
"$cleanmap" heatmap --db "$db" --site demo --layer dirt --slot tue-10 --scale 4 --out "$out/dirt-tue-10.png"
echo "busiest cells on Saturday 12:00-13:00 (x, y in metres; expected people in the cell):"
"$cleanmap" layer --db "$db" --site demo --layer presence --slot sat-12 | tail -n +2 | sort -t, -k3 -g -r | head -5

#!/usr/bin/env bash
# The README's run command: installs what is missing, builds, seeds a demo database on first run
# (a week of missions with the real UCY zara01 pedestrians, and a simulated supermarket: three
# missions recorded by `cleanmap sim` and replayed through the whole pipeline), creates tokens for
# the tablet page and serves the API and the page on http://127.0.0.1:${CLEANMAP_PORT:-8080}/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" --target cleanmap
cleanmap="${CLEANMAP_BUILD_DIR:-$root/build}/server/cleanmap"
db=${CLEANMAP_DB:-$root/demo/cleanmap.db}
port=${CLEANMAP_PORT:-8080}
mkdir -p "$(dirname "$db")"
cd "$root"
if ! "$cleanmap" site list --db "$db" | grep -q '^demo,'; then
  "$cleanmap" demo --db "$db"
fi
if ! "$cleanmap" site list --db "$db" | grep -q '^supermarket,'; then
  logs=$(mktemp -d)
  "$cleanmap" sim --site supermarket --days 1 --mission-hours 9,13,18 --mission-minutes 3 \
    --lidar-hz 5 --azimuth-step 0.4 --floor-hz 0.5 --floor-width 320 --out "$logs" >/dev/null
  "$cleanmap" replay --db "$db" "$logs"/* >/dev/null
  rm -rf "$logs"
fi
stamp=$(date -u +%Y%m%dT%H%M%S)
viewer=$("$cleanmap" token create --db "$db" --role viewer --name "demo-viewer-$stamp")
operator=$("$cleanmap" token create --db "$db" --role operator --name "demo-operator-$stamp")
cat <<MSG

  cleanmap demo: open http://127.0.0.1:$port/ and sign in with a token.
  viewer token:   $viewer
  operator token: $operator
  (tokens are shown once; list or revoke them with: $cleanmap token list|revoke --db $db)

MSG
exec "$cleanmap" serve --db "$db" --port "$port" --web "$root/web"

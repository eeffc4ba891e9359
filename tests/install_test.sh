#!/usr/bin/env bash
# `cmake --install` gives a cleanmap that runs from any folder: the installed binary finds its
# models and the tablet page under its prefix, not in the working directory or the source tree.
#   tests/install_test.sh BUILD_DIR
set -euo pipefail
build=$1
prefix=$(mktemp -d)
pid=""
cleanup() {
  if [[ -n $pid ]]; then kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; fi
  rm -rf "$prefix"
}
trap cleanup EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/cleanmap share/cleanmap/web/index.html share/cleanmap/web/app.js \
         share/cleanmap/data/models/flobot/pedestrian.model share/cleanmap/data/models/flobot/NOTICE \
         share/cleanmap/data/models/legs/leg_forest.yml.gz; do
  [[ -e $prefix/$f ]] || { echo "not installed: $f" >&2; exit 1; }
done
cd "$prefix"  # neither the source tree nor the build tree
"$prefix/bin/cleanmap" serve --db "$prefix/map.db" --port 0 >"$prefix/serve.out" 2>&1 &
pid=$!
port=""
for _ in $(seq 1 100); do
  port=$(sed -n 's#.*http://127.0.0.1:\([0-9]*\)/.*#\1#p' "$prefix/serve.out")
  [[ -n $port ]] && break
  sleep 0.1
done
[[ -n $port ]] || { cat "$prefix/serve.out" >&2; exit 1; }
grep -q "data $prefix/share/cleanmap" "$prefix/serve.out" || {
  echo "the installed server does not use its own data:" >&2; cat "$prefix/serve.out" >&2; exit 1; }
get() {  # status line and body of GET $1
  exec 3<>"/dev/tcp/127.0.0.1/$port"
  printf 'GET %s HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n' "$1" >&3
  cat <&3
  exec 3<&-
}
ready=$(get /readyz)
[[ $ready == "HTTP/1.1 200"* ]] || { echo "readyz: $ready" >&2; exit 1; }
page=$(get /)
[[ $page == "HTTP/1.1 200"* && $page == *"<html"* ]] || { echo "tablet page: ${page:0:200}" >&2; exit 1; }
echo "installed cleanmap serves from $prefix on port $port: ready, tablet page served"

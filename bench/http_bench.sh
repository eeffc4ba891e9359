#!/usr/bin/env bash
# HTTP throughput and latency of a running `cleanmap serve`, measured with wrk at 64 connections:
# a cached heatmap PNG and when-to-clean on the demo site. Prints requests/s and p50/p99 and writes
# them to $OUT (default build/bench-results/http.json).
#   bench/http_bench.sh [SECONDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-10}
build=${CLEANMAP_BUILD_DIR:-$root/build}
cleanmap="$build/server/cleanmap"
out=${OUT:-$build/bench-results/http.json}
mkdir -p "$(dirname "$out")"
work=$(mktemp -d)
trap 'kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; rm -rf "$work"' EXIT

cd "$root"
"$cleanmap" demo --db "$work/bench.db" >/dev/null
token=$("$cleanmap" token create --db "$work/bench.db" --role viewer --name bench)
port=$((20000 + RANDOM % 20000))
# Server and wrk share the machine's two cores, as a server and its clients would.
"$cleanmap" serve --db "$work/bench.db" --port "$port" >"$work/server.log" 2>&1 &
server=$!
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break; sleep 0.1; done

run() {  # name path
  local name=$1 path=$2 url="http://127.0.0.1:$port$2"
  curl -sf -o /dev/null -H "Authorization: Bearer $token" "$url"  # warm the cache
  wrk -t1 -c64 -d"${seconds}s" --latency -H "Authorization: Bearer $token" "$url" \
    >"$work/$name.txt"
  local rps p50 p99 errors
  rps=$(awk '/Requests\/sec/ {print $2}' "$work/$name.txt")
  p50=$(awk '$1 == "50%" {print $2}' "$work/$name.txt")
  p99=$(awk '$1 == "99%" {print $2}' "$work/$name.txt")
  errors=$(awk '/Non-2xx/ {print $5}' "$work/$name.txt")
  echo "$name: $rps requests/s, p50 $p50, p99 $p99, non-2xx ${errors:-0}" >&2
  printf '{"name":"%s","path":"%s","connections":64,"seconds":%s,"requests_per_second":%s,"p50":"%s","p99":"%s","non_2xx":%s}' \
    "$name" "$path" "$seconds" "$rps" "$p50" "$p99" "${errors:-0}"
}

png=$(run cached_heatmap_png "/api/v1/sites/demo/heatmaps/presence.png?slot=sat-12&scale=2")
when=$(run when_to_clean "/api/v1/sites/demo/when-to-clean?zone=street-south&duration=PT45M&from=2026-12-14T08:00:00Z&to=2026-12-14T20:00:00Z")
echo "[$png,$when]" >"$out"
echo "results in $out" >&2

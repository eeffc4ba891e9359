#!/usr/bin/env bash
# A throwaway PostgreSQL cluster for the map-store tests on PostgreSQL (CTest fixture "postgres").
# It lives in DIR (mode 700), listens on a Unix socket there (mode 700) and on no TCP port, and
# trusts only that socket's connections: only its own user (and root) can reach it. As root, the cluster runs as Debian's "postgres" user, since PostgreSQL
# refuses to run as root; DIR is then owned by that user.
#   scripts/pg-cluster.sh start DIR   (re)creates and starts it; prints the server's URL
#   scripts/pg-cluster.sh stop DIR    stops it and removes DIR
set -euo pipefail
command=${1:?usage: pg-cluster.sh start|stop DIR}
dir=${2:?usage: pg-cluster.sh start|stop DIR}
bindir=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -1)
if [[ -z $bindir ]]; then
  echo "pg-cluster: no PostgreSQL server; scripts/install-deps.sh --test installs it" >&2
  exit 1
fi
as_owner=()
if [[ $(id -u) -eq 0 ]]; then as_owner=(runuser -u postgres --); fi

stop() {
  if [[ -f $dir/data/postmaster.pid ]]; then
    "${as_owner[@]}" "$bindir/pg_ctl" -D "$dir/data" -m immediate -w stop >/dev/null 2>&1 || true
  fi
  rm -rf "$dir"
}

case $command in
  start)
    stop
    mkdir -m 700 "$dir"  # fails if something took the name since it was removed
    if ((${#as_owner[@]})); then chown postgres: "$dir"; fi
    # The socket's folder must be reachable by the cluster's user: DIR is under /tmp, not under a
    # checkout that may sit in a private temporary folder.
    "${as_owner[@]}" "$bindir/initdb" -D "$dir/data" -U cleanmap --auth=trust -E UTF8 \
      --locale=C.UTF-8 >"$dir/initdb.log" 2>&1 || { cat "$dir/initdb.log" >&2; exit 1; }
    # fsync off: the tests kill clients, never this server, and a test cluster need not survive
    # a power cut.
    "${as_owner[@]}" "$bindir/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w -t 60 \
      -o "-k $dir -c listen_addresses='' -c unix_socket_permissions=0700 -c fsync=off -c full_page_writes=off -c max_connections=200" \
      start >/dev/null || { cat "$dir/server.log" >&2; exit 1; }
    echo "postgresql://cleanmap@${dir//\//%2F}"
    ;;
  stop) stop ;;
  *) echo "pg-cluster: unknown command $command" >&2; exit 2 ;;
esac

#!/usr/bin/env bash
# Installs exactly the Debian 12 packages cleanmap needs that are not installed yet.
# Idempotent and silent when everything is there. Needs root (or sudo) only when something is missing.
#   scripts/install-deps.sh          build, run and test dependencies
#   scripts/install-deps.sh --bench    also wrk, perf and valgrind, for the benchmarks and profiles
#   scripts/install-deps.sh --browser  also Chromium and Node.js for browser tests
#   scripts/install-deps.sh --test     what every test needs: --browser, and promtool (prometheus)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config ccache clang-format clang libclang-rt-14-dev
  libeigen3-dev libpcl-dev libopencv-dev liboctomap-dev
  libsqlite3-dev sqlite3 libpq-dev zlib1g-dev libcpp-httplib-dev libssl-dev nlohmann-json3-dev libcli11-dev libsvm-dev
  libgtest-dev libgmock-dev libbenchmark-dev libhowardhinnant-date-dev libyaml-cpp-dev tzdata python3
  # ROS 1 bags (recordings/): rosbag_storage with its lz4 and bz2 chunks, the message headers,
  # tf2's transform tree and cv_bridge; libpcap for raw VLP-16 captures.
  librosbag-storage-dev libroslz4-dev libroscpp-core-dev libsensor-msgs-dev libnav-msgs-dev
  libtf2-msgs-dev libtf2-dev libcv-bridge-dev libstd-msgs-dev libgeometry-msgs-dev libpcap-dev
)
for option in "$@"; do
  case "$option" in
    --bench) packages+=(wrk util-linux linux-perf valgrind) ;;
    --test | --browser)
      # promtool checks the /metrics exposition in the tests; the package's service is not started
      # in a container without an init system, and is not needed.
      # postgresql: the throwaway cluster the map-store tests also run on (scripts/pg-cluster.sh).
      if [[ $option == --test ]]; then packages+=(prometheus postgresql); fi
      # A machine may carry its own Node.js (npm bundled): Debian's nodejs/npm only when the
      # commands are missing, since they conflict with such an install.
      packages+=(chromium)
      if ! command -v node >/dev/null || ! command -v npm >/dev/null; then packages+=(nodejs npm); fi
      ;;
    *) echo "install-deps: unknown option $option" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} > 0)); then
  echo "install-deps: installing ${missing[*]}" >&2
  sudo=""
  if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

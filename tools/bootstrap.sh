#!/bin/bash
# One command from a fresh Debian 12 machine to a result: install the build
# dependencies (apt), build libgyrf and the gyrf tool, and identify the drift
# model of the bundled MPU6050 recording (x gyro, counts / 131 = deg/s, 100 Hz).
set -euo pipefail
cd "$(dirname "$0")/.."
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
mapfile -t pkgs < <(grep -v '^#' tools/deps.txt | sed '/^$/d')
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
    export DEBIAN_FRONTEND=noninteractive
    as_root apt-get update -qq
    as_root apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
[ -f build/build.ninja ] || meson setup build >/dev/null
ninja -C build >/dev/null
exec ./build/tools/gyrf/gyrf identify data/mpu6050-imucal-7min.csv.gz --column gx --scale 1/131 "$@"

#!/bin/bash
# One command from a fresh Debian 12 machine to a result: install the build
# dependencies (apt), build libgyrf and the gyrf tool, and run `gyrf demo` on
# the bundled MPU6050 recording (x gyro, counts / 131 = deg/s, 100 Hz): the
# identified drift model, the five filters compared, the Allan terms, plots in
# gyrf-demo/. Usage: bash tools/bootstrap.sh [--bindings] [--browser] [demo options...]
#   --bindings  also install SWIG, python3-dev and Octave for the bindings
#   --browser   also install chromium, chromedriver and selenium (the report pages' browser test)
set -euo pipefail
cd "$(dirname "$0")/.."
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
lists=(tools/deps.txt)
while [ "${1:-}" = "--bindings" ] || [ "${1:-}" = "--browser" ]; do
    [ "$1" = "--bindings" ] && lists+=(tools/deps-bindings.txt)
    [ "$1" = "--browser" ] && lists+=(tools/deps-browser.txt)
    shift
done
mapfile -t pkgs < <(cat "${lists[@]}" | grep -v '^#' | sed '/^$/d' | sort -u)
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
    export DEBIAN_FRONTEND=noninteractive
    as_root apt-get update -qq
    as_root apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
[ -f build/build.ninja ] || meson setup build >/dev/null
ninja -C build tools/gyrf/gyrf >/dev/null   # the demo needs only the tool (and the library)
exec ./build/tools/gyrf/gyrf demo "$@"

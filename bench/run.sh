#!/bin/bash
# Runs the libgyrf Allan benchmarks and the numpy baseline back to back on the
# same machine, and prints libgyrf's speed-up at each size. Usage:
#   bash bench/run.sh [BUILD_DIR]     (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
ninja -C "$build" bench/bench-allan >/dev/null
# The Python with numpy that Meson found for this build.
python=$(cat "$build/python-with-numpy.txt")
[ -n "$python" ] || { echo "bench/run.sh: the build found no Python with numpy" >&2; exit 1; }
out=$(mktemp)
"$build/bench/bench-allan" --benchmark_format=json --benchmark_out="$out" --benchmark_out_format=json >/dev/null
# OPENBLAS variables slow numpy here (see the env notes); this baseline does no BLAS work anyway.
"$python" - "$out" <<'PY'
import json, subprocess, sys
res = json.load(open(sys.argv[1]))
ours = {}
for b in res["benchmarks"]:
    name = b["name"]
    ms = b["real_time"] if b["time_unit"] == "ms" else b["real_time"] / 1e6
    print("%-48s %10.2f ms" % (name, ms))
    if name.startswith("BM_oadev_octave_with_ci/"):
        ours[int(name.split("/")[1])] = ms
for n in sorted(ours):
    if n > 10000000:
        continue
    base = float(subprocess.check_output([sys.executable, "bench/numpy_oadev.py", str(n), "3" if n < 10**7 else "1"])) * 1e3
    print("octave OADEV + CI, n = %-9d libgyrf %9.2f ms   numpy baseline %9.2f ms   speed-up %6.1fx" % (n, ours[n], base, base / ours[n]))
PY
rm -f "$out"

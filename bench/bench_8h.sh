#!/bin/bash
# An 8-hour static recording at 400 Hz, six columns (1.152e7 rows, about
# 771 MB of CSV): `gyrf allan` over all six columns and `gyrf identify
# --method ml` (orders 1..10 by BIC) of one axis, end to end, best of 3 wall
# times with the peak resident memory of that run; `cat` of the same file
# beside them (a plain read from the page cache). Usage:
#   bash bench/bench_8h.sh [BUILD_DIR [WORK_DIR]]   (defaults: build, a temporary folder)
# The file (written once into WORK_DIR, about 30 s): a header
# `gx,gy,gz,ax,ay,az` and numpy.savetxt of standard_normal((11_520_000, 6))
# * 0.01, "%.6g", comma-separated, seed 8.
set -euo pipefail
source "$(dirname "$0")/cli_setup.sh"
[ -x /usr/bin/time ] || { echo "bench_8h.sh: needs /usr/bin/time (Debian package time)" >&2; exit 1; }
file="$work/8h.csv"
if [ ! -f "$file" ]; then
    "$python" -c "
import numpy as np
rng = np.random.default_rng(8)
np.savetxt('$file', rng.standard_normal((11_520_000, 6)) * 0.01, fmt='%.6g', delimiter=',',
           header='gx,gy,gz,ax,ay,az', comments='')
"
fi
best() { # label, command...: best wall time of 3 runs and that run's peak memory
    local label=$1 b=999 mem=0 out t m
    shift
    for _ in 1 2 3; do
        /usr/bin/time -o "$work/time.txt" -f "%e %M" "$@" >/dev/null 2>&1
        out=$(tail -1 "$work/time.txt")
        t=${out% *}
        m=${out#* }
        if awk -v t="$t" -v b="$b" 'BEGIN { exit !(t < b) }'; then
            b=$t
            mem=$m
        fi
    done
    awk -v l="$label" -v t="$b" -v m="$mem" 'BEGIN { printf "%-48s %7.2f s %6.0f MB peak\n", l, t, m / 1024 }'
}
cat "$file" >/dev/null # into the page cache
best "cat 8h.csv (plain read)" cat "$file"
best "gyrf allan, all six columns" "$gyrf" allan "$file" --column gx,gy,gz,ax,ay,az --rate 400 --json
best "gyrf identify --method ml, gx (orders 1..10)" "$gyrf" identify "$file" --column gx --rate 400 --method ml

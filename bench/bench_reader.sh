#!/bin/bash
# The text reader against the baselines of the same run: `cat` (a plain read)
# and `wc -l` of the same file, `zcat` for the .gz. Best of 3 wall times, in
# MB/s of text. Usage:
#   bash bench/bench_reader.sh [BUILD_DIR [WORK_DIR]]   (defaults: build, a temporary folder)
# The files (written once into WORK_DIR, about 1 GB): 1e7 lines of one column
# (numpy.savetxt of standard_normal * 0.01, "%.9g": 141 MB), its gzip (level 6),
# and 1e7 lines of six columns with a header ("%.6g", comma: 669 MB).
# `gyrf info FILE [--column ...]` reads every row and prints the count: the
# reader alone.
set -euo pipefail
source "$(dirname "$0")/cli_setup.sh"
if [ ! -f "$work/one.txt" ]; then
    "$python" -c "
import numpy as np
rng = np.random.default_rng(1)
np.savetxt('$work/one.txt', rng.standard_normal(10_000_000) * 0.01, fmt='%.9g')
rng = np.random.default_rng(2)
np.savetxt('$work/six.csv', rng.standard_normal((10_000_000, 6)) * 0.01, fmt='%.6g', delimiter=',',
           header='gx,gy,gz,ax,ay,az', comments='')
"
    gzip -6 -k "$work/one.txt"
fi
best() { # best wall time of 3 runs of "$@", in s
    local b=999 t0 t1
    for _ in 1 2 3; do
        t0=$(date +%s.%N)
        "$@" >/dev/null
        t1=$(date +%s.%N)
        b=$(awk -v a="$t0" -v z="$t1" -v b="$b" 'BEGIN { d = z - a; print (d < b ? d : b) }')
    done
    echo "$b"
}
row() { # label, bytes of text, time
    awk -v l="$1" -v n="$2" -v t="$3" 'BEGIN { printf "%-44s %7.3f s %8.0f MB/s\n", l, t, n / t / 1e6 }'
}
one=$(stat -c %s "$work/one.txt")
six=$(stat -c %s "$work/six.csv")
cat "$work/one.txt" "$work/six.csv" "$work/one.txt.gz" >/dev/null # into the page cache
row "cat one.txt (plain read)" "$one" "$(best cat "$work/one.txt")"
row "wc -l one.txt" "$one" "$(best wc -l "$work/one.txt")"
row "gyrf info one.txt (1 column)" "$one" "$(best "$gyrf" info "$work/one.txt")"
row "cat six.csv (plain read)" "$six" "$(best cat "$work/six.csv")"
row "wc -l six.csv" "$six" "$(best wc -l "$work/six.csv")"
row "gyrf info six.csv --column (all 6)" "$six" "$(best "$gyrf" info "$work/six.csv" --column gx,gy,gz,ax,ay,az)"
row "zcat one.txt.gz (inflate only)" "$one" "$(best zcat "$work/one.txt.gz")"
row "gyrf info one.txt.gz" "$one" "$(best "$gyrf" info "$work/one.txt.gz")"
row "gyrf allan one.txt --json (end to end)" "$one" "$(best "$gyrf" allan "$work/one.txt" --rate 100 --json)"

#!/usr/bin/env python3
"""libgyrf's Allan deviations against allantools itself, in one process, on the same arrays.

Usage: GYRF_ALLANTOOLS=/path/to/allantools-checkout \\
       PYTHONPATH=build/bindings/python LD_LIBRARY_PATH=build/src \\
       /usr/bin/python3 bench/bench_peers.py [N ...] [--stats oadev,mdev,hdev,totdev] [--repeat K]

GYRF_ALLANTOOLS names a checkout of https://github.com/aewallin/allantools (the
folder holding its `allantools/` package; its source runs as it is with
Debian's numpy and scipy). Without it the benchmark says so and exits 0.

For each statistic and size: allantools' own function (`oadev`, `mdev`,
`hdev`, `totdev`, `data_type="freq"`, `taus="octave"`), then `gyrf.allan`
on the same array at the same averaging factors (those allantools returns),
`input="rate"`, with its intervals and noise identification (libgyrf does
more per call than allantools, which gives a 1/sqrt(N) error bar). Best of
K runs each, alternating the two; the ratio is allantools' time over
libgyrf's; the deviations' largest relative difference says both computed
the same statistic. Default: N = 1e6 and 1e7, K = 3 (1 for allantools'
totdev at 1e7, which takes a while).
"""
import os
import sys
import time

import numpy as np


def parse_args(argv):
    sizes, stats, repeat = [], ["oadev", "mdev", "hdev", "totdev"], 3
    i = 0
    while i < len(argv):
        a = argv[i]
        if a == "--stats":
            stats = argv[i + 1].split(",")
            i += 2
        elif a == "--repeat":
            repeat = int(argv[i + 1])
            i += 2
        else:
            sizes.append(int(float(a)))
            i += 1
    return sizes or [1_000_000, 10_000_000], stats, repeat


def best_of(k, fn):
    best, result = float("inf"), None
    for _ in range(k):
        t = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t)
    return best, result


def main():
    checkout = os.environ.get("GYRF_ALLANTOOLS")
    if not checkout or not os.path.isdir(os.path.join(checkout, "allantools")):
        print("bench_peers: skipped: set GYRF_ALLANTOOLS to a checkout of https://github.com/aewallin/allantools "
              "(the folder holding allantools/)")
        return 0
    sys.path.insert(0, checkout)
    import allantools  # noqa: E402 (from the checkout named above)

    import gyrf

    sizes, stats, repeat = parse_args(sys.argv[1:])
    rate = 100.0
    print(f"allantools {getattr(allantools, '__version__', '?')} from {checkout}; libgyrf {gyrf.__version__}; "
          f"rate {rate:g} Hz, white rate noise, best of {repeat}")
    print(f"{'stat':7} {'n':>9} {'taus':>5} {'allantools s':>13} {'libgyrf s':>10} {'ratio':>7} {'max rel diff':>13}")
    rng = np.random.default_rng(37)
    for n in sizes:
        x = rng.standard_normal(n) * 1e-3
        for stat in stats:
            peer = getattr(allantools, stat)
            k = 1 if (stat == "totdev" and n >= 5_000_000) else repeat
            t_peer, (taus, devs, _, _) = best_of(k, lambda: peer(x, rate=rate, data_type="freq", taus="octave"))
            m = np.rint(np.asarray(taus) * rate).astype(np.int64)
            t_gyrf, res = best_of(k, lambda: gyrf.allan(x, rate, stat=stat, m=m, tail=True))
            by_m = dict(zip(np.rint(res.tau * rate).astype(np.int64), res.dev))
            diffs = [abs(by_m[mi] - d) / d for mi, d in zip(m, devs) if mi in by_m and d > 0]
            missing = sum(1 for mi in m if mi not in by_m)
            note = f" ({missing} taus not computed by libgyrf)" if missing else ""
            print(f"{stat:7} {n:>9} {len(m):>5} {t_peer:>13.4f} {t_gyrf:>10.4f} {t_peer / t_gyrf:>6.1f}x "
                  f"{max(diffs) if diffs else float('nan'):>13.2e}{note}")
            sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())

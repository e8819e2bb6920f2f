#!/usr/bin/env python3
"""Every tau up to T/10 (taus="all": deviations, intervals, noise
identification, IEEE 952 fit) through the Python binding, on white noise plus
a small rate random walk at 100 Hz; best of REPEATS.

Usage: PYTHONPATH=build/bindings/python LD_LIBRARY_PATH=build/src \
       /usr/bin/python3 bench/bench_all_tau.py [N ...]   (default 1e6 1e7)
"""
import sys
import time

import numpy as np

import gyrf

sizes = [int(float(a)) for a in sys.argv[1:]] or [1_000_000, 10_000_000]
for n in sizes:
    rng = np.random.default_rng(3)
    x = rng.standard_normal(n) * 0.01 + np.cumsum(rng.standard_normal(n)) * 1e-5
    best, taus = float("inf"), 0
    for _ in range(2 if n <= 1_000_000 else 1):
        t = time.perf_counter()
        r = gyrf.allan(x, 100.0, taus="all")
        best = min(best, time.perf_counter() - t)
        taus = len(r.tau)
    print(f"all taus of {n:.0e} samples: {taus} taus in {best:.2f} s")

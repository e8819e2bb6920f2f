#!/usr/bin/env python3
"""Python-binding benchmark, one run: gyrf.allan on 1e7 samples against the C
figure (bench-allan's BM_oadev_octave_with_ci/10000000, measured just before in
the same run) and against the allantools-style numpy baseline; then the GIL:
two Allan analyses in two threads against the same two in sequence.

Usage: PYTHONPATH=build/bindings/python bench/bench_python.py BUILD_DIR
"""
import json
import os
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

import gyrf

build = sys.argv[1] if len(sys.argv) > 1 else "build"
here = os.path.dirname(os.path.abspath(__file__))
x = np.random.default_rng(1).standard_normal(10_000_000)


def best_of(k, fn):
    best = float("inf")
    for _ in range(k):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


with tempfile.NamedTemporaryFile(suffix=".json") as out:
    subprocess.run([os.path.join(build, "bench", "bench-allan"), "--benchmark_filter=BM_oadev_octave_with_ci/10000000",
                    "--benchmark_repetitions=3", "--benchmark_out=" + out.name, "--benchmark_out_format=json"],
                   check=True, stdout=subprocess.DEVNULL)
    runs = [b for b in json.load(open(out.name))["benchmarks"] if b.get("run_type") == "iteration"]
    c_s = min(b["real_time"] for b in runs) / 1e3
py_s = best_of(3, lambda: gyrf.allan(x, 100.0))
numpy_s = float(subprocess.check_output([sys.executable, os.path.join(here, "numpy_oadev.py"), str(len(x)), "1"]))
print(f"1e7 samples, octave OADEV + CI: C {c_s * 1e3:.1f} ms, Python {py_s * 1e3:.1f} ms "
      f"({(py_s / c_s - 1) * 100:+.1f} %), numpy baseline {numpy_s * 1e3:.0f} ms ({numpy_s / py_s:.1f}x slower)")

y = x[:4_000_000]
seq = best_of(3, lambda: (gyrf.allan(y, 100.0), gyrf.allan(y, 100.0)))


def two_threads():
    ts = [threading.Thread(target=gyrf.allan, args=(y, 100.0)) for _ in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()


par = best_of(3, two_threads)
print(f"two allan(4e6) calls: sequential {seq * 1e3:.0f} ms, two threads {par * 1e3:.0f} ms, speed-up {seq / par:.2f}x")

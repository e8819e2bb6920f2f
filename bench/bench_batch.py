#!/usr/bin/python3
"""Lot throughput: units per second for 1-hour, 100 Hz, six-axis records.

    PYTHONPATH=build/bindings/python /usr/bin/python3 bench/bench_batch.py [--units N] [--gyrf build/tools/gyrf/gyrf]

Writes N units (default 12) to a temporary folder, each a CSV of 360,000 rows
(gyro x, y, z in rad/s and accelerometer x, y, z in m/s^2; the noise of
tests/cli/lot_generator.py), then characterises the lot, in the same run:
- a plain sequential loop over gyrf.batch.characterize_unit on one thread
  (the baseline), and the same loop in the main thread;
- gyrf.batch.characterize on a thread pool of one thread per core;
- gyrf.batch.characterize on a dask.distributed.LocalCluster, one worker
  process per core (cluster start-up not counted), with Dask's default
  worker environment and with MALLOC_TRIM_THRESHOLD_ left out of it;
- `gyrf batch --jobs 1` and `--jobs <cores>`.
Each is run twice, the faster run kept (the machine is shared). Prints
units/s and each one's ratio to the sequential loop, and the core count.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "cli"))
import lot_generator as lot  # noqa: E402

import gyrf  # noqa: E402

RATE = 100.0
SAMPLES = 360_000  # one hour
ACCEL = {"Q": 0.0, "N": 2e-3, "B": 1e-3, "K": 1e-4, "R": 0.0}


def write_unit(path, seed):
    rng_terms = [lot.TRUTH] * 3
    g = lot.unit(seed, rng_terms, n=SAMPLES, rate=RATE)
    a = lot.unit(seed + 7919, [ACCEL] * 3, n=SAMPLES, rate=RATE) + np.array([0.0, 0.0, 9.80665])
    with open(path, "w") as f:
        f.write("# synthetic six-axis IMU, gyro rad/s, accelerometer m/s^2\nFs,%g\ngx,gy,gz,ax,ay,az\n" % RATE)
        np.savetxt(f, np.column_stack([g, a]), fmt="%.9e", delimiter=",")


def best_of(runs, fn):
    best = float("inf")
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--units", type=int, default=12)
    ap.add_argument("--gyrf", default=os.path.join(HERE, "..", "build", "tools", "gyrf", "gyrf"))
    ap.add_argument("--runs", type=int, default=2)
    args = ap.parse_args()
    cores = os.cpu_count() or 1
    tmp = tempfile.mkdtemp(prefix="gyrf-bench-batch-")
    try:
        root = os.path.join(tmp, "lot")
        os.mkdir(root)
        t0 = time.perf_counter()
        for i in range(args.units):
            write_unit(os.path.join(root, "imu_%03d.csv" % i), 100 + i)
        size = sum(os.path.getsize(os.path.join(root, f)) for f in os.listdir(root))
        print(f"# {args.units} units of {SAMPLES} rows x 6 axes ({size / args.units / 1e6:.0f} MB each), written in "
              f"{time.perf_counter() - t0:.0f} s; {cores} cores")
        opts = gyrf.batch.Options(units="rad/s", columns=["gx", "gy", "gz"], accel_columns=["ax", "ay", "az"])
        units = gyrf.batch.units_of(root)

        def sequential():
            rows = [gyrf.batch.characterize_unit(p, n, opts) for p, n in units]
            assert all(r["status"] == "ok" for r in rows), [r["rows"][0]["reason"] for r in rows]

        def sequential_on_a_thread():
            # The same loop on one thread other than the main one: glibc serves
            # the main thread from its brk heap (trimmed as it shrinks) and
            # other threads from arenas, and here the arenas are faster.
            with ThreadPoolExecutor(1) as one:
                one.submit(sequential).result()

        def threads():
            df = gyrf.batch.characterize(root, jobs=cores, options=opts)
            assert (df.status == "ok").all()

        results = {"sequential loop on one thread (baseline)": best_of(args.runs, sequential_on_a_thread),
                   "sequential loop in the main thread": best_of(args.runs, sequential),
                   f"thread pool, {cores} threads": best_of(args.runs, threads)}
        import dask
        from dask.distributed import Client, LocalCluster
        # Twice: with Dask's default worker environment (its nanny sets
        # MALLOC_TRIM_THRESHOLD_=65536, which sends every large allocation to
        # mmap) and with that variable left out, as docs/fleet.md advises.
        for label, environ in (("default environment", None),
                               ("MALLOC_TRIM_THRESHOLD_ unset", {"OMP_NUM_THREADS": 1, "MKL_NUM_THREADS": 1,
                                                                 "OPENBLAS_NUM_THREADS": 1})):
            config = {} if environ is None else {"distributed.nanny.pre-spawn-environ": environ}
            # The nanny writes its environment into this process's before it
            # spawns a worker (which inherits it): the first cluster's stays.
            os.environ.pop("MALLOC_TRIM_THRESHOLD_", None)
            with dask.config.set(config), warnings.catch_warnings():
                warnings.simplefilter("ignore")
                with LocalCluster(n_workers=cores, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, Client(cluster) as client:
                    client.run(lambda: __import__("gyrf.batch") and __import__("pandas"))  # imports before the clock

                    def on_dask():
                        df = gyrf.batch.characterize(root, client=client, options=opts)
                        assert (df.status == "ok").all()
                    results[f"Dask LocalCluster, {cores} workers, {label}"] = best_of(args.runs, on_dask)
        out = os.path.join(tmp, "out")
        os.mkdir(out)
        for jobs in (1, cores):
            def cli(jobs=jobs):
                table = os.path.join(out, f"r{jobs}.csv")
                for p in (table, table + ".journal"):
                    if os.path.exists(p):
                        os.remove(p)
                subprocess.run([args.gyrf, "batch", root, "--out", table, "--units", "rad/s", "--column", "gx,gy,gz",
                                "--accel-column", "ax,ay,az", "--jobs", str(jobs), "--quiet", "--plot", "none"],
                               check=True, stdout=subprocess.DEVNULL)
            results[f"gyrf batch --jobs {jobs}"] = best_of(args.runs, cli)
        base = results["sequential loop on one thread (baseline)"]
        for name, seconds in results.items():
            print(f"{name:62s} {args.units / seconds:7.2f} units/s   {seconds:7.2f} s   x{base / seconds:5.2f} "
                  "the sequential loop")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The parameter tables of docs/imu-params.md: `gyrf imu` on every real IMU reachable.

Usage: imu_table.py GYRF SOURCE_ROOT [EXTRA_DATA]   (Debian's python3)

One markdown row per recording and axis: noise density and random walk with their
68 % intervals, bias instability, the closed-loop agreement and the length verdict.
EXTRA_DATA is the folder holding adis16405-calgary/ (CC BY-NC-SA; never in the tree).
Not part of `meson test` (tests/cli/test-imu.py asserts the behaviour); this prints
the figures the docs quote.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

gyrf, root = sys.argv[1], sys.argv[2]
extra = sys.argv[3] if len(sys.argv) > 3 else None
runs = [("MPU6050 imucal (bundled)", os.path.join(root, "data", "mpu6050-imucal-7min.csv.gz"),
         ["--column", "gx,gy,gz", "--scale", "1/131", "--units", "deg/s", "--accel-column", "ax,ay,az",
          "--accel-scale", "9.80665/16384"])]
if extra:
    for run in range(1, 7):
        path = os.path.join(extra, "adis16405-calgary", f"adis16405_rep{run}_gyro_counts.csv.gz")
        runs.append((f"ADIS16405 run {run}", path, ["--column", "gx_count,gy_count,gz_count", "--rate", "100",
                                                    "--scale", "0.05", "--units", "deg/s"]))


def est(e, scale, digits=3):
    if not e["resolved"]:
        return f"< {e['upper'] * scale:.{digits}g}"
    lo, hi = e["ci68"]
    return f"{e['value'] * scale:.{digits}g} [{lo * scale:.{digits}g}, {hi * scale:.{digits}g}]"


print("| recording | axis | N (68 %) | K (68 %) | bias instability | closed loop (median, worst) | record |")
print("| --- | --- | --- | --- | --- | --- | --- |")
with tempfile.TemporaryDirectory() as tmp:
    for name, path, args in runs:
        r = subprocess.run([gyrf, "imu", path, *args, "--format", "json", "--json", "--quiet", "--out", tmp],
                           capture_output=True, text=True, check=True)
        j = json.loads(r.stdout)
        for a in j["axes"]:
            gyro = a["sensor"] == "gyroscope"
            # gyro: deg/sqrt(h), deg/h/sqrt(h), deg/h; accel: micro-g/sqrt(Hz), m/s^2/sqrt(h) x 1e3 (mm/s^2/sqrt(h)), micro-g
            deg = 180 / math.pi
            n_scale, k_scale, b_scale = (deg * 60, deg * 3600 ** 1.5, deg * 3600) if gyro else (1e6 / 9.80665, 60e3, 1e6 / 9.80665)
            bi = a["bias_instability"]
            b = ("" if bi["resolved"] else "< ") + f"{bi['value'] * b_scale:.3g}" + (f" at {bi['tau']:.3g} s" if bi["resolved"] else "")
            cl = a["closed_loop"]
            rec = a["record"]
            verdict = ("long enough" if rec["long_enough"] else
                       (f"> {rec['hours_for_random_walk_20pct']:.3g} h" if rec["hours_is_lower_bound"] and rec["hours_for_random_walk_20pct"]
                        else f"{rec['hours_for_random_walk_20pct']:.3g} h" if rec["hours_for_random_walk_20pct"] else "longer (K unresolved)"))
            print(f"| {name} | {a['axis']} | {est(a['noise_density'], n_scale)} | {est(a['random_walk'], k_scale)} | {b} | "
                  f"{100 * cl['median_rel_error']:.1f} %, {cl['worst_ratio']:.2f}x | {verdict} |")

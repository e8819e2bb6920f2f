#!/usr/bin/env python3
"""gyrf.imu_params and `gyrf imu` write the same files from the same samples.

Usage: test_imu_cli.py GYRF ROOT. TAP on stdout. The recordings: the bundled
MPU6050 (text, --rate) and the sunsided MPU6050 (host stamps), read here with
numpy from their gzip text, and a real driver bag (imu_tools' Phidgets) read
with gyrf.read. Every format of the library's table must be byte-identical,
and the two must refuse the same bad input with the same message.
"""
import gzip
import os
import subprocess
import sys
import tempfile

import numpy as np

import gyrf

GYRF, ROOT = sys.argv[1], sys.argv[2]
results = []


def check(ok, what):
    results.append(bool(ok))
    print(("ok" if ok else "not ok") + f" {len(results)} - " + " | ".join(str(what).splitlines()))


def columns(path, names):
    """The named columns of a gzip CSV: the header is the first row holding them (a preamble may precede it)."""
    with gzip.open(path, "rt") as f:
        rows = [line for line in f if not line.startswith("#")]
    at = next(i for i, r in enumerate(rows) if set(names) <= set(r.strip().split(",")))
    header = rows[at].strip().split(",")
    data = np.loadtxt(rows[at + 1:], delimiter=",")
    return {n: np.ascontiguousarray(data[:, header.index(n)]) for n in names}


def cli(args, out):
    return subprocess.run([GYRF, "imu", *args, "--out", out, "--quiet"], capture_output=True, text=True)


def same_files(tag, args, params):
    with tempfile.TemporaryDirectory() as out:
        r = cli(args + ["--report", os.path.join(out, "report.html")], out)
        check(r.returncode == 0, f"{tag}: gyrf imu exit 0 ({r.stderr.strip()[-200:]})")
        differ = []
        for fmt, name in gyrf.imu.formats().items():
            with open(os.path.join(out, name), encoding="utf-8") as f:
                if f.read() != params.write(fmt):
                    differ.append(fmt)
        check(not differ, f"{tag}: every format byte-identical to gyrf imu's ({', '.join(gyrf.imu.formats())}; "
                          f"differ: {differ})")
        with open(os.path.join(out, "report.html"), encoding="utf-8") as f:
            page = f.read()
        check(page == params.report(), f"{tag}: ImuParams.report() byte-identical to gyrf imu --report "
                                       f"({len(page)} bytes)")


bundled = os.path.join(ROOT, "data", "mpu6050-imucal-7min.csv.gz")
c = columns(bundled, ["gx", "gy", "gz", "ax", "ay", "az"])
gyro = np.column_stack([c[n] * (1.0 / 131.0) for n in ("gx", "gy", "gz")])
accel = np.column_stack([c[n] * (9.80665 / 16384.0) for n in ("ax", "ay", "az")])
p = gyrf.imu_params(None, gyro, accel, rate=100, gyro_unit="deg/s", names=["gx", "gy", "gz", "ax", "ay", "az"],
                    file=bundled, choice="mean", inflate=1.5)
same_files("bundled MPU6050, --rate 100 --choose mean --inflate 1.5",
           [bundled, "--column", "gx,gy,gz", "--scale", "1/131", "--units", "deg/s", "--accel-column", "ax,ay,az",
            "--accel-scale", "9.80665/16384", "--rate", "100", "--choose", "mean", "--inflate", "1.5"], p)

sunsided = os.path.join(ROOT, "tests", "reference", "recordings", "mpu6050_unmoved_x_forward_10min.csv.gz")
c = columns(sunsided, ["t_s", "gx_dps", "gy_dps", "gz_dps"])
p = gyrf.imu_params(c["t_s"], np.column_stack([c["gx_dps"], c["gy_dps"], c["gz_dps"]]), gyro_unit="deg/s",
                    names=["gx_dps", "gy_dps", "gz_dps"], file=sunsided, rate=200)
same_files("sunsided MPU6050, host stamps, sensor rate 200 Hz (the decimation warning)",
           [sunsided, "--time-column", "t_s", "--column", "gx_dps,gy_dps,gz_dps", "--units", "deg/s", "--rate", "200"], p)
check(any("not the sensor's 200 Hz" in w for w in p.warnings), f"... Python has the rate warning ({p.warnings[:1]})")

bag = os.path.join(ROOT, "tests", "fixtures", "bags", "imu_tools", "phidgets_imu_upside_down.bag")
rec = gyrf.read(bag)
# The bag's rate as gyrf.read gives it: the library's grid of the source's stamps (with header.seq), as gyrf imu's.
p = gyrf.imu_params(None, rec.gyro, rec.accel, rate=rec.rate, names=rec.channels[:6], file=bag)
with tempfile.TemporaryDirectory() as out:
    r = cli([bag, "--format", "json"], out)
    import json
    j = json.load(open(os.path.join(out, "imu_params.json")))
    ours = json.loads(p.to_json())
    keys = ("noise_density", "random_walk", "bias_instability")
    # value, sigma, interval and upper bound of each (null where none), as JSON compares them
    same = len(ours["axes"]) == len(j["axes"]) == 6 and all(
        a[k] == b[k] for a, b in zip(ours["axes"], j["axes"]) for k in keys)
    check(r.returncode == 0 and j["rate_hz"] == rec.rate and same,
          f"Phidgets bag through gyrf.read: the six axes' N, K and bias instability exactly gyrf imu's "
          f"(N upper bounds {[a['noise_density']['upper'] for a in ours['axes']]})")

# The same refusal, the same text.
with tempfile.TemporaryDirectory() as d:
    short = os.path.join(d, "short.csv")
    with open(short, "w") as f:
        f.write("gx\n" + "".join(f"{0.01 * (i % 7)}\n" for i in range(2)))
    r = cli([short, "--column", "gx", "--units", "deg/s", "--rate", "100"], d)
    try:
        gyrf.imu_params(None, np.array([0.0, 0.01]), rate=100, gyro_unit="deg/s", names=["gx"])
        message = None
    except gyrf.DataError as e:
        message = str(e)
    check(r.returncode == 2 and message and message in r.stderr,
          f"two samples: exit 2 and gyrf.DataError with the same text ({message!r} in {r.stderr.strip()!r})")

print(f"1..{len(results)}")
sys.exit(0 if all(results) else 1)

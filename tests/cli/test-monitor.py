#!/usr/bin/env python3
"""gyrf monitor on real recordings: given a baseline that gyrf imu wrote from
the first half of a record, the monitor reports the second half consistent
(no alarm, exit 0) and flags the same second half with its white noise
doubled by added noise (N degraded on every axis, its factor near 2, exit
3). The bundled MPU6050 (imucal, 7 min) and the sunsided MPU6050 (10.9 min,
host stamps of buffered bursts); the ADIS16405 runs through GYRF_EXTRA_DATA
(skipped with a message without it). And a flight log replayed through its
topic (the written DataFlash log's GYR+ACC).

Usage: test-monitor.py GYRF SOURCE_ROOT. TAP on stdout. Needs numpy.
"""
import gzip
import json
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
except ImportError as e:
    print(f"1..0 # SKIP {e.name} not installed (apt-get install python3-numpy)")
    sys.exit(0)

GYRF, ROOT = sys.argv[1], sys.argv[2]
count = failed = 0


def check(ok, what):
    global count, failed
    count += 1
    failed += not ok
    print(("ok" if ok else "not ok") + f" {count} - " + " | ".join(str(what).splitlines()))


def run(*args):
    return subprocess.run([GYRF, *args], capture_output=True, text=True)


def load(path):
    """(header, rows) of a CSV(.gz), preamble lines (Fs,100) kept apart."""
    lines = (gzip.open(path, "rt") if path.endswith(".gz") else open(path)).read().splitlines()
    start = next(i for i, line in enumerate(lines) if line and not line[0].isdigit() and "," in line and
                 all(not c.strip().replace(".", "").replace("-", "").isdigit() for c in line.split(",")) and
                 i + 1 < len(lines) and lines[i + 1][:1] in "-0123456789")
    return lines[:start], lines[start], np.loadtxt(lines[start + 1:], delimiter=",")


def write(path, preamble, header, rows):
    with open(path, "w") as f:
        f.write("".join(p + "\n" for p in preamble) + header + "\n")
        np.savetxt(f, rows, delimiter=",", fmt="%.10g")


def case(name, path, columns, extra, tmp, scale=1.0):
    preamble, header, data = load(path)
    names = header.split(",")
    idx = [names.index(c) for c in columns]
    half = len(data) // 2
    first, second = os.path.join(tmp, name + "-first.csv"), os.path.join(tmp, name + "-second.csv")
    write(first, preamble, header, data[:half])
    write(second, preamble, header, data[half:])
    base = os.path.join(tmp, name + "-base")
    col = ["--column", ",".join(columns), "--units", "deg/s"] + extra
    r = run("imu", first, *col, "--format", "json", "--out", base, "--quiet")
    check(r.returncode == 0, f"{name}: gyrf imu on the first half ({r.stderr.strip()[-160:]})")
    params = os.path.join(base, "imu_params.json")
    mon = ["--baseline", params, "--fast", "--json", "--quiet"] + col
    r = run("monitor", second, *mon)
    lines = [json.loads(x) for x in r.stdout.splitlines() if x.startswith("{")]
    alarms = [x for x in lines if x["type"] == "event" and (x.get("verdict") == "degraded" or x["kind"] != "verdict")]
    windows = [x for x in lines if x["type"] == "window"]
    last = windows[-1]["axes"] if windows else []
    check(r.returncode == 0 and not alarms and windows and all(a["N"]["verdict"] == "consistent" for a in last),
          f"{name}: the second half consistent ({len(windows)} windows, N factors "
          f"{[round(a['N'].get('factor', 0), 3) for a in last]}, alarms {alarms[:3]}, exit {r.returncode})")
    # The same half with its white noise doubled: N(0, 3 s^2) added, s^2 the
    # baseline's AVAR at one sample (the white noise's per-sample variance).
    base_json = json.load(open(params))
    noisy = data[half:].copy()
    rng = np.random.default_rng(7)
    for k, c in enumerate(idx):
        avar0 = base_json["axes"][k]["allan"]["dev"][0] ** 2  # rad/s
        sd = np.sqrt(3 * avar0) * 180 / np.pi / scale         # in the file's unit
        noisy[:, c] += rng.standard_normal(len(noisy)) * sd
    noisy_path = os.path.join(tmp, name + "-noisy.csv")
    write(noisy_path, preamble, header, noisy)
    r = run("monitor", noisy_path, *mon)
    lines = [json.loads(x) for x in r.stdout.splitlines() if x.startswith("{")]
    flagged = {x["axis"]: x["factor"] for x in lines if x["type"] == "event" and x.get("term") == "N"
               and x.get("verdict") == "degraded"}
    windows = [x for x in lines if x["type"] == "window"]
    factors = [a["N"].get("factor", 0) for a in windows[-1]["axes"]] if windows else []
    check(r.returncode == 3 and len(flagged) == len(columns) and all(1.6 <= f <= 2.4 for f in factors),
          f"{name}: white noise doubled: N degraded on {sorted(flagged)}, factors now {[round(f, 3) for f in factors]} "
          f"(exit {r.returncode})")


with tempfile.TemporaryDirectory() as tmp:
    case("imucal", os.path.join(ROOT, "data", "mpu6050-imucal-7min.csv.gz"), ["gx", "gy", "gz"],
         ["--scale", "1/131"], tmp, scale=1 / 131)
    case("sunsided", os.path.join(ROOT, "tests", "reference", "recordings", "mpu6050_unmoved_x_forward_10min.csv.gz"),
         ["gx_dps", "gy_dps", "gz_dps"], ["--time-column", "t_s"], tmp)
    extra = os.environ.get("GYRF_EXTRA_DATA", "")
    folder = os.path.join(extra, "adis16405-calgary")
    if extra and os.path.isdir(folder):
        for rep in (1, 2):
            case(f"adis16405-run{rep}", os.path.join(folder, f"adis16405_rep{rep}_gyro_counts.csv.gz"),
                 ["gx_count", "gy_count", "gz_count"], ["--rate", "100", "--scale", "0.05"], tmp, scale=0.05)
    else:
        print("# SKIP the ADIS16405 runs: GYRF_EXTRA_DATA is not set to the folder holding adis16405-calgary/ "
              "(CC BY-NC-SA data, not bundled)")

    # A flight log replayed by its topic: a baseline from the log itself.
    log = os.path.join(ROOT, "tests", "fixtures", "dataflash", "gyr_acc_isb.bin")
    base = os.path.join(tmp, "log-base")
    r = run("imu", log, "--topic", "GYR+ACC", "--format", "json", "--out", base, "--quiet")
    r = run("monitor", log, "--topic", "GYR+ACC", "--baseline", os.path.join(base, "imu_params.json"), "--fast")
    check(r.returncode == 0 and "t=" in r.stdout and "gyro_x" in r.stdout,
          f"a DataFlash log replayed by --topic GYR+ACC ({r.stdout[:120]!r} {r.stderr.strip()[-120:]})")
    r = run("monitor", os.path.join(ROOT, "data", "mpu6050-imucal-7min.csv.gz"), "--topic", "IMU",
            "--baseline", os.path.join(base, "imu_params.json"))
    check(r.returncode == 2 and "not a bag or flight log" in r.stderr, f"--topic on a text file: refused ({r.stderr.strip()})")

print(f"1..{count}")
sys.exit(1 if failed else 0)

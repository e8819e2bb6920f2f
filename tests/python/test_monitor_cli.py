#!/usr/bin/env python3
"""gyrf.Monitor and `gyrf monitor` give the same results from the same samples.

Usage: test_monitor_cli.py GYRF ROOT. TAP on stdout. The bundled MPU6050
(imucal, 7 min at 100 Hz): a baseline written by gyrf imu from its first half;
the second half with its white noise doubled (added noise, seeded) monitored
by the tool (--json lines) and by gyrf.Monitor (the samples pushed in blocks
of uneven sizes): every window's verdicts, estimates, factors and intervals,
and every event, equal; the worst verdict and the exit status agree.
"""
import gzip
import json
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


lines = gzip.open(os.path.join(ROOT, "data", "mpu6050-imucal-7min.csv.gz"), "rt").read().splitlines()
head = next(i for i, line in enumerate(lines) if line.startswith("ax,"))
data = np.loadtxt(lines[head + 1:], delimiter=",")
half = len(data) // 2
with tempfile.TemporaryDirectory() as tmp:
    first = os.path.join(tmp, "first.csv")
    with open(first, "w") as f:
        f.write("Fs,100\n" + lines[head] + "\n")
        np.savetxt(f, data[:half], delimiter=",", fmt="%.10g")
    r = subprocess.run([GYRF, "imu", first, "--column", "gx,gy,gz", "--scale", "1/131", "--units", "deg/s",
                        "--format", "json", "--out", os.path.join(tmp, "base"), "--quiet"], capture_output=True, text=True)
    check(r.returncode == 0, f"gyrf imu on the first half ({r.stderr.strip()[-120:]})")
    baseline = os.path.join(tmp, "base", "imu_params.json")
    rng = np.random.default_rng(3)
    second = data[half:, 3:6] / 131.0  # deg/s
    second = second + rng.standard_normal(second.shape) * 0.09  # about sqrt(3) times the white noise's sd
    noisy = os.path.join(tmp, "noisy.csv")
    with open(noisy, "w") as f:
        f.write("Fs,100\ngx,gy,gz\n")
        np.savetxt(f, second, delimiter=",", fmt="%.17g")
    r = subprocess.run([GYRF, "monitor", noisy, "--baseline", baseline, "--units", "deg/s", "--fast", "--json",
                        "--quiet"], capture_output=True, text=True)
    tool = [json.loads(x) for x in r.stdout.splitlines()]
    tool_windows = [x for x in tool if x["type"] == "window"]
    tool_events = [x for x in tool if x["type"] == "event"]

    m = gyrf.Monitor(baseline, rate=100)
    x = np.radians(np.loadtxt(noisy, delimiter=",", skiprows=2))
    t = np.arange(len(x)) / 100.0
    windows, events = [], []
    for a, b in ((0, 7), (7, 1000), (1000, 1001), (1001, len(x))):
        w, e = m.push(t[a:b], x[a:b])
        windows += w
        events += e
    check(len(windows) == len(tool_windows) and len(windows) > 100, f"{len(windows)} windows, the tool {len(tool_windows)}")
    same = True
    for pw, tw in zip(windows, tool_windows):
        same &= abs(pw["t_s"] - tw["t_s"]) < 1e-9
        for ta in tw["axes"]:
            pa = pw[ta["axis"]]
            same &= pa["faults"] == ([] if ta["faults"] == "-" else ta["faults"].split(","))
            for term in ("N", "B", "K"):
                same &= pa[term]["verdict"] == ta[term]["verdict"]
                if "factor" in ta[term]:
                    same &= pa[term]["factor"] == ta[term]["factor"] and list(pa[term]["ci95"]) == ta[term]["ci95"]
                    same &= pa[term]["estimate"] == ta[term]["estimate"]
    check(same, "every window's verdicts, estimates, factors and intervals equal the tool's")
    strip = [{k: v for k, v in e.items()} for e in events]
    tool_strip = [{k: v for k, v in e.items() if k != "type"} for e in tool_events]
    check(strip == tool_strip and any(e.get("verdict") == "degraded" for e in strip),
          f"every event equals the tool's ({len(strip)}: {strip[:3]})")
    check(m.worst == 1 and r.returncode == 3, f"worst: a term degraded (Python {m.worst}, the tool's exit {r.returncode})")
    try:
        m.push(t[:3], x[:3, :2])
        check(False, "two columns for three axes: refused")
    except ValueError as e:
        check("one column per axis" in str(e), f"two columns for three axes: ValueError ({e})")
    try:
        gyrf.Monitor('{"axes": 3}')
        check(False, "not a baseline: refused")
    except gyrf.DataError as e:
        check("axes" in str(e), f"not a baseline: gyrf.DataError ({e})")

print(f"1..{len(results)}")
sys.exit(0 if all(results) else 1)

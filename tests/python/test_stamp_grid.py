"""One stamp-grid implementation: gyrf.stamp_grid (Python, through the C
API) and `gyrf info --json` (the tool, reading the same stamps from a text
column) give the same rate, gaps and missing samples on every simulated
stamp class of tests/api/test_stamp_grid.c, and the missing samples match
the truth each class was made with.

usage: test_stamp_grid.py GYRF_EXECUTABLE"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "cli"))
from tap_report import finish, report  # noqa: E402

import gyrf  # noqa: E402

rng = np.random.default_rng(34)


def classes():
    """(name, stamps in s, samples truly missing)"""
    n = 6000
    k = np.arange(n, dtype=np.float64)
    yield "jitter +-30 %", 0.01 * k + 0.0015 * rng.uniform(-1, 1, n), 0
    late = 0.004 * k + np.where(rng.uniform(size=n) < 0.05, 0.004 * rng.uniform(0.3, 0.9, n), 0.0)
    yield "late stamps", late, 0
    yield "drift 200 ppm", 0.005 * (1 + 2e-4) * k + 0.0005 * rng.uniform(-1, 1, n), 0
    idx = k.copy()
    for at in range(500, n, 500):
        idx[at:] += 1 + (at // 500) % 7
    yield "lost samples", 0.02 * idx + 0.002 * rng.uniform(-1, 1, n), int(idx[-1] - k[-1])
    idx = k.copy()
    for at in range(300, n, 300):
        idx[at:] += 1 + (at // 300) % 40  # stalls without a counter: gaps
    yield "stalls, no counter", 0.02 * idx + 0.002 * rng.uniform(-1, 1, n), int(idx[-1] - k[-1])
    idx = k + (k // 186)  # the USB pattern: a single sample lost every 186
    usb = 0.004 * idx + 0.0002 * rng.uniform(size=n) + np.where(rng.uniform(size=n) < 0.02, 0.0024 * rng.uniform(size=n), 0)
    yield "USB 250 Hz pattern", usb, int(idx[-1] - k[-1])
    bursts = np.concatenate([0.01 * (b + 9) + 0.005 * rng.uniform() + 2e-4 * np.arange(10) for b in range(0, n, 10)])
    yield "host bursts", bursts, 0


with tempfile.TemporaryDirectory(prefix="gyrf-stamps.") as tmp:
    for name, t, truth in classes():
        path = os.path.join(tmp, "stamps.csv")
        with open(path, "w") as f:
            f.write("t,x\n")
            for v in t:
                f.write(f"{v!r},0.5\n")
        py = gyrf.stamp_grid(t)
        r = subprocess.run([sys.argv[1], "info", path, "--time-column", "t", "--column", "x", "--json"],
                           capture_output=True, text=True)
        tool = json.loads(r.stdout) if r.returncode == 0 else {}
        s = tool.get("stamps") or next((a.get("stamps") for a in tool.get("series", []) if isinstance(a, dict)), None) \
            or {}
        same = bool(s) and all(s.get(key) == py[key] for key in ("rate_hz", "gaps", "missing_samples"))
        report(same and py["missing_samples"] == truth,
               f"{name}: Python {py['rate_hz']:.6f} Hz, {py['gaps']} gaps, {py['missing_samples']} missing "
               f"(truth {truth}); gyrf info the same", r.stderr[-400:] + r.stdout[-400:])
# Bags: gyrf.read's rate and gaps (the bag source's grid, header.seq used)
# are gyrf info's, on the two driver-pattern bags.
DRIVERS = os.path.join(HERE, "..", "fixtures", "bags", "drivers")
truth = json.load(open(os.path.join(DRIVERS, "truth.json")))
for name, want in truth.items():
    path = os.path.join(DRIVERS, name)
    rec = gyrf.read(path)
    r = subprocess.run([sys.argv[1], "info", path, "--json"], capture_output=True, text=True)
    j = json.loads(r.stdout) if r.returncode == 0 else {}
    s = next((t.get("stamps") for t in j.get("topics", []) if t.get("name") == want["topic"]), None) or {}
    report(s.get("rate_hz") == rec.rate and s.get("gaps") == rec.gaps and s.get("missing_samples") == rec.lost
           and s.get("stalls") == rec.stalls and rec.lost == want["missing_samples"] and rec.stalls == want["stalls"],
           f"{name}: gyrf.read {rec.rate:.6f} Hz, {rec.gaps} gaps, {rec.lost} lost, {rec.stalls} stalls; gyrf info the same",
           r.stderr[-300:])
finish()

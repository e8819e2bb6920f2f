#!/usr/bin/env python3
"""Every path of the tool and the library that starts threads, each on the
smallest input that still takes it, checked against numbers computed here.

Usage: test-threads.py GYRF. TAP on stdout. Needs numpy. Small enough to run
under ThreadSanitizer (CI's tsan stage runs the suite `threads`, this test
with it); the thresholds named below are the code's own:
- the text reader's block pipeline (a reading thread and parsers, every
  regular file past its first block): a 6 MB CSV, every row back in order
  (the Allan deviation at m = 1, 2 from numpy over the values written);
- the pre-treatment's two halves (Hampel scan and ADF sums from 2^18 rows)
  and the exact ML's two halves (a steady stretch over 2^17 samples): an
  AR(1) + white noise record of 2^18 + 1000 samples, the coefficient and
  the two variances within 4 of their standard errors of the generating
  values;
- the threaded all-tau OADEV (from 1e9 terms): --taus all on 1.2e5 samples,
  the deviations at five taus equal to numpy's direct sums to 1e-9;
- `gyrf batch --jobs 2`: four units, each row's N equal to `gyrf allan`'s
  on the same file;
- the Monte Carlo pool of `gyrf mc`: the KF's RMSE within 10 % of the
  steady-state Riccati value computed here.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
except ImportError as e:
    print(f"1..0 # SKIP {e.name} not installed (apt-get install python3-numpy)")
    sys.exit(0)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tap_report import finish, report  # noqa: E402

GYRF = sys.argv[1]
tmp = tempfile.mkdtemp(prefix="gyrf-threads.")
rng = np.random.default_rng(20261222)


def gyrf(*args):
    return subprocess.run([GYRF, *args, "--quiet"], capture_output=True, text=True)


def oadev(y, m):
    """Overlapping ADEV at averaging factor m (per sample units), the direct sum."""
    x = np.concatenate([[0.0], np.cumsum(y)])
    d = x[2 * m:] - 2 * x[m:-m] + x[:-2 * m]
    return math.sqrt(float(np.sum(d * d)) / (2.0 * m * m * len(d)))


# Block pipeline: 6 MB of text is three 2 MiB blocks past the first.
y = rng.standard_normal(300_000)
path = os.path.join(tmp, "blocks.csv")
np.savetxt(path, y, fmt="%.17g", header="x", comments="")
r = gyrf("allan", path, "--rate", "100", "--taus", "0.01,0.02", "--json")
ok = r.returncode == 0
if ok:
    j = json.loads(r.stdout)
    want = [oadev(y, 1), oadev(y, 2)]
    ok = j["n"] == len(y) and all(abs(g / w - 1) < 1e-12 for g, w in zip(j["dev"], want))
report(ok, f"reader pipeline: {os.path.getsize(path) / 1e6:.1f} MB, every row back in order", r.stderr[-300:])

# Two halves: pre-treatment (2^18 rows) and the ML's steady stretch (2^17).
n = (1 << 18) + 1000
a_true, q_true, r_true = 0.8, 1.0, 0.5
z = np.zeros(n)
w = math.sqrt(q_true) * rng.standard_normal(n)
for k in range(1, n):
    z[k] = a_true * z[k - 1] + w[k]
yy = z + math.sqrt(r_true) * rng.standard_normal(n)
path = os.path.join(tmp, "ar1.csv")
np.savetxt(path, yy, fmt="%.17g", header="y", comments="")
r = gyrf("identify", path, "--rate", "100", "--method", "ml", "--order", "1", "--json")
ok, detail = r.returncode == 0, r.stderr[-300:]
if ok:
    j = json.loads(r.stdout)
    a, a_se = j["coef"][0], j["coef_se"][0]
    ok = (abs(a - a_true) < 4 * a_se and abs(j["noise_var"] - q_true) < 4 * j["noise_var_se"]
          and abs(j["measurement_var"] - r_true) < 4 * j["measurement_var_se"])
    detail = f"a {a} +- {a_se}, q {j['noise_var']} +- {j['noise_var_se']}, r {j['measurement_var']} +- {j['measurement_var_se']}"
report(ok, f"identify --method ml on {n} samples (two-halves pre-treatment and ML) recovers AR(1) + noise", detail)

# Threaded OADEV: all taus to T/10 of 1.2e5 samples is 1.3e9 terms.
y = rng.standard_normal(120_000)
path = os.path.join(tmp, "alltau.csv")
np.savetxt(path, y, fmt="%.17g", header="x", comments="")
r = gyrf("allan", path, "--rate", "1", "--taus", "all", "--json")
ok, detail = r.returncode == 0, r.stderr[-300:]
if ok:
    j = json.loads(r.stdout)
    taus = j["taus"]
    picks = [0, 1, len(taus) // 3, len(taus) // 2, len(taus) - 1]
    errs = [abs(j["dev"][i] / oadev(y, int(round(taus[i]))) - 1) for i in picks]
    ok = len(taus) >= 10_000 and max(errs) < 1e-9
    detail = f"{len(taus)} taus, relative errors {errs}"
report(ok, "allan --taus all on 1.2e5 samples (threaded OADEV) equals the direct sums to 1e-9", detail)

# batch --jobs 2: two workers, each unit's N as gyrf allan reads it.
lot = os.path.join(tmp, "lot")
os.mkdir(lot)
for u in range(4):
    np.savetxt(os.path.join(lot, f"unit_{u}.csv"), 1e-3 * (1 + u) * rng.standard_normal(20_000), fmt="%.17g",
               header="Fs,100\ngx", comments="")
out = os.path.join(tmp, "lot.csv")
r = subprocess.run([GYRF, "batch", lot, "--out", out, "--jobs", "2", "--column", "gx", "--units", "rad/s", "--quiet"],
                   capture_output=True, text=True)
ok, detail = r.returncode == 0 and os.path.exists(out), r.stderr[-300:]
if ok:
    import csv
    rows = {row["unit"]: row for row in csv.DictReader(open(out, newline=""))}
    for u in range(4):
        a = gyrf("allan", os.path.join(lot, f"unit_{u}.csv"), "--column", "gx", "--units", "rad/s", "--json")
        # gyrf allan gives N in rad/sqrt(h); the lot table in rad/s/sqrt(Hz) (1/60 of it)
        n_allan = json.loads(a.stdout)["noise"]["fit"]["N"]["value"] / 60 if a.returncode == 0 else float("nan")
        got = float(rows[f"unit_{u}"]["noise_density"])
        ok = ok and abs(got / n_allan - 1) < 1e-12 and abs(got / (1e-3 * (1 + u) / 10) - 1) < 0.05
        detail += f" unit_{u}: batch {got} allan {n_allan};"
report(ok, "batch --jobs 2: four units, each N equal to gyrf allan's and within 5 % of the truth", detail)

# mc: the thread pool of runs; the KF's RMSE against the steady Riccati value.
a_mc, q_mc, r_mc = 0.9, 1.0, 1.0
p = q_mc
for _ in range(1000):  # steady predicted variance of the scalar AR(1) + noise filter
    p = a_mc * a_mc * (p - p * p / (p + r_mc)) + q_mc
steady_rmse = math.sqrt(p - p * p / (p + r_mc))
r = gyrf("mc", "--ar", str(a_mc), "--q", str(q_mc), "--r", str(r_mc), "--runs", "8", "--n", "4000",
         "--methods", "kf,pf", "--particles", "50", "--json")
ok, detail = r.returncode == 0, r.stderr[-300:]
if ok:
    j = json.loads(r.stdout)
    ok = abs(j["rmse"]["kf"] / steady_rmse - 1) < 0.1 and j["rmse"]["pf"]["50"] >= 0.95 * j["rmse"]["kf"]
    detail = f"kf {j['rmse']['kf']} pf {j['rmse']['pf']} steady {steady_rmse}"
report(ok, f"mc over a thread pool: KF RMSE within 10 % of the steady value {steady_rmse:.4f}", detail)

finish()

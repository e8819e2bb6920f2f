#!/usr/bin/env python3
"""What a user sees on real recordings: rates, terms and defaults that are right.

Usage: test-user-path.py GYRF SOURCE_ROOT. TAP on stdout. Expected values come
from the data themselves (span and count of the stamps, holes cut on purpose),
never from libgyrf.
"""
import gzip
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tap_report import finish, report  # noqa: E402
import tempfile

GYRF, ROOT = sys.argv[1], sys.argv[2]
SUNSIDED = os.path.join(ROOT, "tests", "reference", "recordings", "mpu6050_unmoved_x_forward_10min.csv.gz")
tmp = tempfile.mkdtemp(prefix="gyrf-user-path.")




def gyrf(*args):
    return subprocess.run([GYRF, *args], capture_output=True, text=True)


def write(name, lines):
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


# --- Time stamps that come in bursts (host stamps of a USB MPU6050) ---------
rows = gzip.open(SUNSIDED, "rt").read().splitlines()
stamps = [float(r.split(",")[0]) for r in rows[1:]]
mean_rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])  # 99.32 Hz: span and count
r = gyrf("allan", SUNSIDED, "--time-column", "t_s", "--column", "gx_dps", "--units", "deg/s", "--json")
j = json.loads(r.stdout) if r.returncode == 0 else {}
report(r.returncode == 0 and abs(j.get("rate_hz", 0) - mean_rate) < 0.1,
       f"bursty stamps: rate {j.get('rate_hz')} Hz within 0.1 of span/count {mean_rate:.3f}", r.stderr)
report("gap" not in r.stderr, "bursty stamps: no invented gaps", r.stderr)
n_fit = j.get("noise", {}).get("fit", {}).get("N", {}).get("value", 0)
report(0.72 < n_fit < 0.80, f"bursty stamps: ARW {n_fit} deg/sqrt(h) (0.76 at the true rate)")

# The same recording with 200 rows (2.0 s) cut out: one gap, 200 samples
# give or take the burst jitter (the floor of the lateness moves by ~1 period).
cut = rows[:30001] + rows[30201:]
r = gyrf("allan", write("cut.csv", cut), "--time-column", "t_s", "--column", "gx_dps", "--json")
import re  # noqa: E402
m = re.search(r"(\d+) gaps? in t_s, (\d+) samples? missing \(largest \d+ before line (\d+)\)", r.stderr)
report(r.returncode == 0 and m and m.group(1) == "1" and abs(int(m.group(2)) - 200) <= 5 and m.group(3) == "30002",
       "bursty stamps with a 2 s hole: one gap of ~200 samples before line 30002", r.stderr)

# An evenly stamped 100 Hz series with a 2 s hole, and one with one sample lost.
even = [k / 100.0 for k in range(60000)]
for hole, desc in ((200, "2 s hole"), (1, "one lost sample")):
    t = even[:20000] + even[20000 + hole:]
    r = gyrf("allan", write("even.csv", ["t,x"] + [f"{a:.4f},{(k * 7919) % 13 - 6}" for k, a in enumerate(t)]),
             "--time-column", "t", "--json")
    m = re.search(r"(\d+) gaps? in t, (\d+) samples? missing \(largest \d+ before line (\d+)\)", r.stderr)
    report(r.returncode == 0 and m and (m.group(1), m.group(2), m.group(3)) == ("1", str(hole), "20002")
           and abs(json.loads(r.stdout)["rate_hz"] - 100.0) < 1e-6,
           f"even stamps with a {desc}: exactly 1 gap of {hole} before line 20002 at 100 Hz", r.stderr)

# A change of rate stops with the line where it changes (data line 30000 is
# file line 30002; the run median places it within a few steps).
t = [k / 100.0 for k in range(30000)] + [300 + k / 50.0 for k in range(30000)]
r = gyrf("allan", write("two-rates.csv", ["t,x"] + [f"{a:.4f},{k % 5}" for k, a in enumerate(t)]), "--time-column", "t")
at = re.search(r"two-rates\.csv:(\d+): t: the sample rate changes here", r.stderr)
report(r.returncode == 2 and at is not None and abs(int(at.group(1)) - 30002) <= 3,
       "100 Hz then 50 Hz: an error naming file and line", r.stderr)
t = even[:100] + [0.5] + even[101:1000]
r = gyrf("allan", write("back.csv", ["t,x"] + [f"{a:.4f},{k % 5}" for k, a in enumerate(t)]), "--time-column", "t")
report(r.returncode == 2 and "back.csv:102:" in r.stderr and "go back" in r.stderr, "a stamp going back: file:line", r.stderr)

# filter: bursts are not gaps (no prediction-only steps), a hole is.
r = gyrf("filter", SUNSIDED, "--time-column", "t_s", "--column", "gx_dps", "--method", "kf", "--ar", "0.5", "--q", "1",
         "--r", "1", "--json", "--quiet")
j = json.loads(r.stdout) if r.returncode == 0 else {}
report(r.returncode == 0 and j.get("gaps") == 0 and j.get("missing_samples") == 0,
       "filter on bursty stamps: no gap steps", r.stderr[-300:])

# --- Noise terms from every statistic (each has its own response) ----------
# The five-term gyro of the noise-term tests (closed-form generators): every
# term within 3 sigma of the truth whatever the statistic; a term the
# statistic cannot see (a ramp in HDEV/OHDEV/TOTDEV) is not reported.
from importlib import util as _util  # noqa: E402
spec = _util.spec_from_file_location("nt", os.path.join(os.path.dirname(os.path.abspath(__file__)), "noise_generator.py"))
nt = _util.module_from_spec(spec)
spec.loader.exec_module(nt)
five = os.path.join(tmp, "five.txt")
nt.gyro(2026).tofile(five, sep="\n", format="%.17g")
for stat, blind in (("mdev", ()), ("tdev", ()), ("hdev", ("R",)), ("ohdev", ("R",)), ("totdev", ("R",))):
    r = gyrf("allan", five, "--rate", str(nt.RATE), "--stat", stat, "--json")
    fit = json.loads(r.stdout)["noise"]["fit"] if r.returncode == 0 else {}
    bad = []
    for k, truth in nt.TRUTH.items():
        t = fit.get(k, {})
        if k in blind:
            if t.get("value") is not None:
                bad.append(f"{k} reported ({t.get('value')}) though {stat} does not respond to it")
            continue
        if t.get("value") is None or not t.get("sigma") or abs(t["value"] - truth) > 3 * t["sigma"]:
            bad.append(f"{k} = {t.get('value')} +- {t.get('sigma')} (truth {truth})")
    report(r.returncode == 0 and not bad, f"--stat {stat}: every term within 3 sigma of the truth", "; ".join(bad) + r.stderr)

# Real data: N from MDEV agrees with N read off the OADEV table itself
# (dev(tau) sqrt(tau) at the white-noise taus, x 60 for deg/sqrt(h)); it was
# about sqrt(2) low with the Allan coefficients.
BUNDLED = os.path.join(ROOT, "data", "mpu6050-imucal-7min.csv.gz")
for path, args, taus in ((SUNSIDED, ["--column", "gx_dps", "--rate", "99.32"], (0.3, 3.0)),
                         (BUNDLED, ["--column", "gx", "--scale", "1/131"], (0.3, 3.0))):
    o = json.loads(gyrf("allan", path, *args, "--units", "deg/s", "--json").stdout)
    white = [d * t ** 0.5 * 60 for t, d in zip(o["taus"], o["dev"]) if taus[0] <= t <= taus[1]]
    reading = sum(white) / len(white)
    r = gyrf("allan", path, *args, "--units", "deg/s", "--stat", "mdev", "--json")
    n_mdev = json.loads(r.stdout)["noise"]["fit"]["N"]["value"] if r.returncode == 0 else 0
    report(abs(n_mdev / reading - 1) < 0.10,
           f"{os.path.basename(path)}: N from mdev {n_mdev:.3f} within 10 % of the OADEV reading {reading:.3f} deg/sqrt(h)")
# --- The unreliable tail carries no term ---------------------------------
# Default taus stop at T/10; --tail shows the rest. Every slope-line term is
# the asymptote through one point with EDF >= 5, read back here with the
# IEEE 952 forms (Q = dev tau/sqrt3, N = dev sqrt(tau), B = dev/0.664,
# K = dev sqrt(3/tau), R = dev sqrt2/tau; deg/s units: N x60, B x3600,
# K x3600^1.5, R x3600^2); Q, which a 1/131 deg/s LSB at 99 Hz puts near
# 2e-5 deg, must not come from the falling tail (it read 0.07 deg there).
to_deg = {"Q": 1.0, "N": 60.0, "B": 3600.0, "K": 3600.0 ** 1.5, "R": 3600.0 ** 2}
asym = {"Q": lambda d, t: d * t / 3 ** 0.5, "N": lambda d, t: d * t ** 0.5, "B": lambda d, t: d / (2 * 0.6931471805599453 / 3.141592653589793) ** 0.5,
        "K": lambda d, t: d * (3 / t) ** 0.5, "R": lambda d, t: d * 2 ** 0.5 / t}
T = (len(stamps)) / 99.32
for tail in ([], ["--tail"]):
    r = gyrf("allan", SUNSIDED, "--column", "gx_dps", "--rate", "99.32", "--units", "deg/s", "--taus", "10", *tail, "--json")
    o = json.loads(r.stdout)
    longest = max(o["taus"])
    report((longest <= T / 10 + 1e-9) if not tail else (longest > T / 3),
           f"--taus 10 {' '.join(tail)}: longest tau {longest:.1f} s of a {T:.0f} s record")
    bad = []
    for k, f in o["noise"]["slopes"].items():
        if f["value"] is None:
            continue
        if not any(e >= 5 and abs(asym[k](d, t) * to_deg[k] / f["value"] - 1) < 1e-6
                   for t, d, e in zip(o["taus"], o["dev"], o["edf"])):
            bad.append(f"{k} = {f['value']} is on no point with EDF >= 5")
    q = o["noise"]["slopes"]["Q"]["value"]
    if q is not None and q > 1e-3:
        bad.append(f"slope Q = {q} deg read off the tail")
    report(not bad, f"--taus 10 {' '.join(tail)}: slope terms rest on points with EDF >= 5, no tail Q", "; ".join(bad))

# --- Defaults of the bundled file apply to it alone; replay like every command
# (the first 20 000 rows: demo identifies by ML, which a sanitizer build pays dearly for)
SUN_SHORT = write("sun-short.csv", gzip.open(SUNSIDED, "rt").read().splitlines()[:20001])
o = json.loads(gyrf("allan", SUN_SHORT, "--column", "gx_dps", "--rate", "99.32", "--units", "deg/s", "--json").stdout)
white = [d * t ** 0.5 * 60 for t, d in zip(o["taus"], o["dev"]) if 0.3 <= t <= 3.0]
sun_reading = sum(white) / len(white)  # ~0.78 deg/sqrt(h), read off the table
r = gyrf("demo", SUN_SHORT, "--column", "gx_dps", "--rate", "99.32", "--units", "deg/s", "--no-plots", "--json", "--quiet")
n_demo = json.loads(r.stdout)["raw_allan"]["N"] if r.returncode == 0 else 0
report(abs(n_demo / sun_reading - 1) < 0.10,
       f"demo FILE --column gx_dps: raw ARW {n_demo:.3f} deg/sqrt(h), the data's {sun_reading:.3f} (the bundled 1/131 not applied)", r.stderr[-300:])
r = gyrf("demo", SUN_SHORT, "--column", "gx_dps", "--rate", "99.32", "--no-plots", "--json", "--quiet")
j = json.loads(r.stdout) if r.returncode == 0 else {}
n_none = j.get("raw_allan", {}).get("N", 0)
report(abs(n_none * 60 / sun_reading - 1) < 0.10 and "deg" not in json.dumps(j.get("raw_allan", {}).get("units", {})),
       f"demo FILE without --units: N {n_none:.4g} in the input's own unit, not labelled deg", r.stderr[-300:])

# record of the bundled file: the column asked for, named, scaled; without
# --column the first numeric column under its own name (it was labelled "rate").
r = gyrf("record", BUNDLED, "--out", os.path.join(tmp, "b.csv"), "--duration", "0.3s", "--column", "gx", "--scale", "1/131", "--quiet")
rows = open(os.path.join(tmp, "b.csv")).read().splitlines() if r.returncode == 0 else []
src = [ln.split(",") for ln in gzip.open(BUNDLED, "rt").read().splitlines() if ln and ln[0] in "-0123456789"]
gx = [float(c[3]) * (1 / 131) for c in src[:30]]  # the tool multiplies by the parsed 1/131
data = [ln for ln in rows if ln and ln[0] in "-0123456789"]
report(r.returncode == 0 and "t,gx" in rows and [float(d.split(",")[1]) for d in data] == gx[:len(data)] and len(data) == 30,
       "record BUNDLED --column gx --scale 1/131: header t,gx, values gx/131 (0.3 s = 30 rows)", r.stderr + "\n".join(rows[:5]))
r = gyrf("record", BUNDLED, "--out", os.path.join(tmp, "b2.csv"), "--duration", "0.1s", "--quiet")
rows = open(os.path.join(tmp, "b2.csv")).read().splitlines() if r.returncode == 0 else []
report(r.returncode == 0 and "t,ax" in rows, "record BUNDLED without --column: the first numeric column, named ax", "\n".join(rows[:4]))

# record of a gyrf recording reproduces it exactly, every column, 1 and 3 axes.
import random  # noqa: E402
random.seed(7)
for axes in (["rate"], ["x", "y", "z"]):
    body = [f"{k / 100!r}," + ",".join(repr(random.gauss(0, 1)) for _ in axes) for k in range(60)]
    src_path = write(f"rec{len(axes)}.csv", ["Fs,100", "# gyrf record of test", "t," + ",".join(axes)] + body)
    out = os.path.join(tmp, f"again{len(axes)}.csv.gz")
    r = gyrf("record", src_path, "--out", out, "--quiet")
    again = gzip.open(out, "rt").read().splitlines() if r.returncode == 0 else []
    same = [[float(c) for c in ln.split(",")] for ln in again[3:]] == [[float(c) for c in ln.split(",")] for ln in body]
    report(r.returncode == 0 and again[0] == "Fs,100" and again[2] == "t," + ",".join(axes) and same,
           f"record of a {len(axes)}-axis gyrf recording reproduces every row and column exactly (bit for bit)", r.stderr + "\n".join(again[:5]))

# --- CSV numbers: the shortest form that reads back to the same double ----
sim = write("sim.csv", gyrf("simulate", "--ar", "0.9", "--q", "0.01", "--r", "1", "--n", "2000", "--seed", "3").stdout.splitlines())
csv_out = gyrf("filter", sim, "--column", "measurement", "--rate", "100", "--method", "kf", "--ar", "0.9", "--q", "0.01", "--r", "1", "--quiet").stdout
js = json.loads(gyrf("filter", sim, "--column", "measurement", "--rate", "100", "--method", "kf", "--ar", "0.9", "--q", "0.01", "--r", "1", "--quiet", "--json").stdout)
rows = [ln.split(",") for ln in csv_out.splitlines()[1:]]
ax = js["axes"][0]
exact = all(float(r[1]) == m and float(r[2]) == e and float(r[3]) == sd
            for r, m, e, sd in zip(rows, ax["measurement"], ax["estimate"], ax["std"])) and len(rows) == 2000
longest = max(len(tok) - len(repr(float(tok)).replace(".0e", "e").removesuffix(".0")) for r in rows for tok in r)
report(exact and longest <= 0, f"filter CSV: {len(rows)} rows read back exactly, no number longer than its shortest form "
       f"({len(csv_out) / len(rows):.0f} bytes/row)", f"exact {exact}, excess digits {longest}")
a_csv = gyrf("allan", sim, "--column", "measurement", "--rate", "100", "--csv").stdout.splitlines()[1:]
report(all(len(tok) <= len(repr(float(tok))) for ln in a_csv for tok in ln.split(",")), "allan --csv: shortest forms")

# --- identify says what it does, and what the user must not miss ----------
ar4 = write("ar4.csv", gyrf("simulate", "--ar", "0.5,0.2,0.15,0.1", "--q", "1", "--r", "0", "--n", "5000", "--seed", "9").stdout.splitlines())
r = gyrf("identify", ar4, "--column", "measurement", "--rate", "100", "--max-order", "2", "--json")
j = json.loads(r.stdout) if r.returncode == 0 else {}
report("identifying AR(1..2) by" in r.stderr and "5000 samples" in r.stderr,
       "identify: one line on stderr (not a terminal) saying what it identifies", r.stderr)
report(j.get("order") == 2 and j.get("order_at_limit") is True and "stopped at its limit" in r.stderr,
       "identify: an order at the search limit is a warning and a JSON flag", r.stderr)
r = gyrf("identify", SUNSIDED, "--column", "gx_dps", "--rate", "99.32", "--method", "ml", "--order", "1", "--units", "deg/s", "--json")
j = json.loads(r.stdout) if r.returncode == 0 else {}
lb = j.get("ljung_box", {}).get("p")
report(lb is not None and lb < 0.05 and j.get("residuals_white") is False and "fail the Ljung-Box test" in r.stderr,
       f"identify ML on the MPU6050: residuals fail Ljung-Box (p = {lb}): warned and flagged", r.stderr)
r = gyrf("identify", SUNSIDED, "--column", "gx_dps", "--rate", "99.32", "--method", "ml", "--order", "1", "--units", "deg/s", "--quiet")
report("var(w) = " in r.stdout and "(deg/s)^2" in r.stdout.split("var(w) = ")[1].split("\n")[0] and r.stderr == "",
       "identify: var(w) and var(v) with their unit; --quiet silences stderr", r.stderr)

# --- The language of the field: navigation names for a rate gyro ----------
nav = {"quantization", "flicker angle", "angle random walk", "bias instability", "rate random walk"}
tf = {"white PM", "flicker PM", "white FM", "flicker FM", "random-walk FM"}
o = json.loads(gyrf("allan", BUNDLED, "--column", "gx", "--scale", "1/131", "--json").stdout)
txt = gyrf("allan", BUNDLED, "--column", "gx", "--scale", "1/131").stdout
report(set(o["noise_type"]) <= nav and o["noise_type"][0] == "angle random walk" and "angle random walk" in txt and "white FM" not in txt,
       f"rate input: noise types by their navigation names ({', '.join(sorted(set(o['noise_type'])))})")
o = json.loads(gyrf("allan", BUNDLED, "--column", "gx", "--scale", "1/131", "--noise-names", "tf", "--json").stdout)
o2 = json.loads(gyrf("allan", BUNDLED, "--column", "gx", "--input", "angle", "--json").stdout)
report(set(o["noise_type"]) <= tf and o["noise_type"][0] == "white FM" and set(o2["noise_type"]) <= tf,
       "--noise-names tf, and an angle input: time-and-frequency names")

# --- Plots of long records are thinned (min/max per pixel column) ---------
# (GYRF_TEST_SCALE=small, CI's sanitizer stage: 2e5 samples, still 170 per pixel column.)
N_BIG = 200000 if os.environ.get("GYRF_TEST_SCALE") == "small" else 1000000
big = os.path.join(tmp, "big.csv")
with open(big, "w") as f:
    f.write(gyrf("simulate", "--ar", "0.999", "--q", "1e-4", "--r", "1", "--n", str(N_BIG), "--seed", "2").stdout)
png = os.path.join(tmp, "f.png")
r = gyrf("filter", big, "--column", "measurement", "--rate", "100", "--method", "kf", "--ar", "0.999", "--q", "1e-4",
         "--r", "1", "--units", "deg/s", "--quiet", "--plot", png)
if "plots" in r.stderr and "not" in r.stderr:
    print("# plot check skipped: built without PLplot")
else:
    chk = subprocess.run([sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)), "check_png.py"), png,
                          "1200", "420"], capture_output=True, text=True)
    report(r.returncode == 0 and chk.returncode == 0 and os.path.getsize(png) < 2_000_000,
           f"filter --plot of {N_BIG:.0e} samples: a valid 1200x420 PNG of {os.path.getsize(png) if os.path.exists(png) else 0} bytes "
           "(time measured in bench/, not here)", r.stderr + chk.stdout + chk.stderr)
    svg = os.path.join(tmp, "f.svg")
    r = gyrf("filter", big, "--column", "measurement", "--rate", "100", "--method", "kf", "--ar", "0.999", "--q", "1e-4",
             "--r", "1", "--quiet", "--plot", svg)
    report(r.returncode == 0 and os.path.getsize(svg) < 1_500_000,
           f"filter --plot of {N_BIG:.0e} samples as SVG: {os.path.getsize(svg) if os.path.exists(svg) else 0} bytes (was 7.6 MB at 1e5)")

# --units none wherever demo takes it (allan refused it before).
ok_none = all(gyrf(cmd, BUNDLED, "--column", "gx", "--scale", "1/131", "--units", "none", *extra_args).returncode == 0
              for cmd, extra_args in (("allan", []), ("identify", []),
                                      ("filter", ["--method", "kf", "--ar", "0.5", "--q", "1", "--r", "1", "--quiet"])))
report(ok_none, "--units none is accepted by allan, identify and filter")

# --- --taus all works (it ran 442 s on 1e6 samples, then "out of memory") --
# Here on 1e5 samples (the 1e6 timing is in bench/): every factor up to T/10,
# each row the OADEV the test computes itself with numpy at a few m.
import numpy as np  # noqa: E402
wn = np.random.default_rng(11).standard_normal(100000)
wpath = os.path.join(tmp, "white.txt")
np.savetxt(wpath, wn, fmt="%.17g")
r = gyrf("allan", wpath, "--rate", "100", "--taus", "all", "--csv")
rows = [list(map(float, ln.split(","))) for ln in r.stdout.splitlines()[1:]]
xa = np.concatenate([[0.0], np.cumsum(wn - wn.mean()) * 0.01])
def oadev_np(m):
    d = xa[2 * m:] - 2 * xa[m:-m] + xa[:-2 * m]
    return np.sqrt(np.sum(d * d) / (2 * len(d) * (m * 0.01) ** 2))
worst = max(abs(rows[m - 1][1] / oadev_np(m) - 1) for m in (1, 7, 8, 9, 100, 1234, 9999, 10000))
report(r.returncode == 0 and len(rows) == 10000 and r.stderr.count("memory") == 0 and worst < 1e-10,
       f"--taus all --csv on 1e5 samples: {len(rows)} taus (m = 1..n/10), OADEV within {worst:.1e} of numpy", r.stderr[-300:])

extra = os.environ.get("GYRF_EXTRA_DATA")
adis = os.path.join(extra or "", "adis16405-calgary", "adis16405_rep1_gyro_counts.csv.gz")
if extra and os.path.exists(adis):
    pub = [tuple(map(float, line.split(",")[:2])) for line in open(os.path.join(os.path.dirname(adis), "published_adev_rep1_avar.csv")).read().splitlines()[1:]]
    white = [d * t ** 0.5 * 60 for t, d in pub if 0.5 <= t <= 5.0]  # the published ADEV, deg/s
    reading = sum(white) / len(white)
    r = gyrf("allan", adis, "--rate", "100", "--column", "gx_count", "--scale", "0.05", "--units", "deg/s", "--stat", "mdev", "--json")
    n_mdev = json.loads(r.stdout)["noise"]["fit"]["N"]["value"] if r.returncode == 0 else 0
    report(abs(n_mdev / reading - 1) < 0.10, f"ADIS16405 run 1 x: N from mdev {n_mdev:.3f} within 10 % of {reading:.3f}")
    r = gyrf("allan", adis, "--rate", "100", "--column", "gx_count", "--scale", "0.05", "--units", "deg/s", "--taus", "10", "--json")
    q = json.loads(r.stdout)["noise"]["slopes"]["Q"]["value"]
    report(q is None or q < 1e-2, f"ADIS16405 run 1 x --taus 10: slope Q {q} (was 9.38 deg off the tail; the LSB gives ~1e-4)")
else:
    print("# ADIS16405 check skipped: set GYRF_EXTRA_DATA to the folder holding adis16405-calgary/")

finish()

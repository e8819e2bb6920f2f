#!/usr/bin/env python3
"""gyrf batch: a synthetic production lot characterised, judged and resumed.

Usage: test-batch.py GYRF FIXTURES [SOURCE_ROOT]. TAP on stdout. Needs numpy.

The lot (lot_generator.py, closed forms independent of libgyrf): 200 units of
three gyro axes, each with the five IEEE 952 terms at known values; ten of
them deliberate outliers (one axis, or all three, with N, B or K several
times the lot's), and three recordings that cannot be read (a truncated bag,
an empty file, a file of an unknown format). Checked:
- every outlier flagged, no good unit flagged at k = 4;
- N, B and K of the good units within 3 of their stated sigmas of the truth
  (at least 99 % of them: 3 sigma leaves 0.27 % outside by chance) and all
  within 5;
- each unreadable unit one failed row with its reason, the exit status the
  number of failed units;
- the verdicts against a limits file;
- a batch killed halfway (SIGKILL, then SIGINT) and run again gives the same
  table byte for byte, recomputing none of the finished units.
Real recordings: the bundled MPU6050 one gives the numbers `gyrf imu` gives;
with $GYRF_EXTRA_DATA (the non-free ADIS16405 runs; skipped without it), the
six runs as a lot: each axis's N the same as `gyrf imu`'s and, for run 1,
within 3 % of N read off the Allan deviation the SMAC-Group published for it
(ADEV x sqrt(tau) over the white-noise stretch 0.16-0.64 s).
"""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

try:
    import numpy as np
except ImportError as e:
    print(f"1..0 # SKIP {e.name} not installed (apt-get install python3-numpy)")
    sys.exit(0)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lot_generator as lot  # noqa: E402

GYRF, FIXTURES = sys.argv[1], sys.argv[2]
SOURCE_ROOT = sys.argv[3] if len(sys.argv) > 3 else os.path.join(FIXTURES, "..", "..")
count = failed = 0


def check(ok, what):
    global count, failed
    count += 1
    failed += not ok
    print(("ok" if ok else "not ok") + f" {count} - " + " | ".join(str(what).splitlines()))


# Ten outliers: (unit index, axes, term, factor).
OUTLIERS = [(7, [0], "N", 2.5), (23, [1], "N", 3.0), (41, [2], "N", 2.0), (58, [0], "B", 3.0), (77, [1], "B", 4.0),
            (96, [2], "B", 3.0), (115, [0], "K", 3.0), (134, [1], "K", 4.0), (153, [2], "K", 3.0),
            (172, [0, 1, 2], "N", 2.0)]
BAD = {"unit_truncated.mcap": "truncated", "unit_empty.csv": "empty", "unit_notes.pdf": "unknown format"}
UNITS = 200
if os.environ.get("GYRF_TEST_SCALE") == "small":
    # CI's sanitizer stages: 60 units, the same ten outliers at proportional places.
    OUTLIERS = [(u * 60 // UNITS, axes, term, f) for u, axes, term, f in OUTLIERS]
    UNITS = 60


def make_lot(root):
    outlier_of = {u: (axes, term, f) for u, axes, term, f in OUTLIERS}
    for i in range(UNITS):
        terms = [dict(lot.TRUTH) for _ in range(3)]
        if i in outlier_of:
            axes, term, f = outlier_of[i]
            for a in axes:
                terms[a][term] *= f
        lot.write_csv(os.path.join(root, "unit_%03d.csv" % i), lot.unit(1000 + i, terms))
    with open(os.path.join(FIXTURES, "bags", "imu_zstd.mcap"), "rb") as f:
        bag = f.read()
    with open(os.path.join(root, "unit_truncated.mcap"), "wb") as f:
        f.write(bag[: len(bag) // 2])
    open(os.path.join(root, "unit_empty.csv"), "w").close()
    with open(os.path.join(root, "unit_notes.pdf"), "wb") as f:
        f.write(b"%PDF-1.4\n%\xe2\xe3\xcf\xd3\n1 0 obj << /Length 256 >>\nstream\n" + bytes(range(256)) + b"\nendstream\n")


def run(args, **kw):
    return subprocess.run([GYRF, "batch"] + args, capture_output=True, text=True, **kw)


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(s):
    return float(s) if s not in ("", None) else float("nan")


tmp = tempfile.mkdtemp(prefix="gyrf-batch-")
try:
    lot_dir = os.path.join(tmp, "lot")
    out_dir = os.path.join(tmp, "out")
    os.mkdir(lot_dir)
    os.mkdir(out_dir)
    make_lot(lot_dir)
    common = ["--units", "rad/s", "--column", "gx,gy,gz", "--jobs", "2", "--quiet"]
    limits = os.path.join(tmp, "limits.yaml")
    with open(limits, "w") as f:
        f.write("# rad/s based\ngyroscope:\n  noise_density: 1.5e-3\n  bias_instability: {max: 1.2e-2}\n"
                "  random_walk: {max: 8.0e-3}\nmin_hours: 0.05\n")
    full = os.path.join(out_dir, "full.csv")
    t0 = time.monotonic()
    r = run([lot_dir, "--out", full, "--limits", limits] + common)
    elapsed = time.monotonic() - t0
    check(r.returncode == len(BAD), f"exit status {r.returncode} = the number of failed units, {len(BAD)}: {r.stderr[-300:]}")
    rows = read_rows(full)
    check(len(rows) == 3 * UNITS + len(BAD), f"{len(rows)} rows: 3 per good unit and 1 per failed unit")
    print(f"# {UNITS + len(BAD)} units in {elapsed:.1f} s with --jobs 2")

    # Failures, one row each with its reason.
    by_unit = {}
    for row in rows:
        by_unit.setdefault(row["unit"], []).append(row)
    for name, words in BAD.items():
        unit = name.rsplit(".", 1)[0]
        got = by_unit.get(unit, [])
        check(len(got) == 1 and got[0]["status"] == "failed" and words in got[0]["reason"].lower()
              and got[0]["verdict"] == "error", f"{name}: one failed row, reason {got[0]['reason'] if got else None!r}")

    # Outliers: every deliberate one flagged on its axis, no good unit flagged.
    axis_names = ["gx", "gy", "gz"]
    term_col = {"N": "noise_density", "B": "bias_instability", "K": "random_walk"}
    flagged = {(r["unit"], r["axis"]) for r in rows if r["outlier"] == "true"}
    expected = {("unit_%03d" % u, axis_names[a]) for u, axes, _, _ in OUTLIERS for a in axes}
    for u, axes, term, f in OUTLIERS:
        for a in axes:
            row = next(r for r in by_unit["unit_%03d" % u] if r["axis"] == axis_names[a])
            check(row["outlier"] == "true" and term_col[term] in row["outlier_terms"],
                  f"unit_{u:03d} {axis_names[a]} ({term} x {f}) flagged: {row['outlier_terms']!r}")
    wrongly = sorted(flagged - expected)
    check(not wrongly, f"no good unit flagged at k = 4 (flagged: {wrongly})")
    summary = json.load(open(os.path.join(out_dir, "full.lot.json")))
    check(summary["units"] == UNITS + len(BAD) and summary["failed"] == len(BAD) and summary["k_sigma"] == 4,
          "lot summary: units, failed, k")
    check(len(summary["groups"]) == 9 and all(g["outlier_test"] for g in summary["groups"]),
          "lot summary: median and spread for 3 axes x 3 terms")
    with open(os.path.join(out_dir, "full.lot.png"), "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "the lot plot is a PNG")

    # Parameters against the truth on the good units.
    outlier_units = {"unit_%03d" % u for u, _, _, _ in OUTLIERS}
    good = [r for r in rows if r["status"] == "ok" and r["unit"] not in outlier_units]
    for term, col in (("N", "noise_density"), ("B", "b_coefficient"), ("K", "random_walk")):
        # An unresolved term counts as inside when its upper bound covers the truth.
        z = np.array([(num(r[col]) - lot.TRUTH[term]) / num(r[col + "_sigma"]) if r[col + "_resolved"] == "true"
                      else (0.0 if num(r[col + "_upper"]) >= lot.TRUTH[term] else np.inf) for r in good])
        resolved = np.array([r[col + "_resolved"] == "true" for r in good])
        inside3 = float(np.mean(np.abs(z) <= 3))
        for r, zz in zip(good, z):
            if abs(zz) > 3:
                print(f"# {term} beyond 3 sigma: {r['unit']} {r['axis']} {col} {r[col]} sigma {r[col + '_sigma']} "
                      f"resolved {r[col + '_resolved']} upper {r.get(col + '_upper')} z {zz:.2f}")
        zr = z[resolved]
        check(inside3 >= 0.99 and np.all(np.abs(zr) <= 5) and resolved.mean() >= 0.99,
              f"{term}: {100 * inside3:.2f} % of {len(z)} good axes within 3 sigma of {lot.TRUTH[term]:g} or under "
              f"their upper bound (>= 99 %); {int((~resolved).sum())} unresolved; largest resolved |z| "
              f"{np.max(np.abs(zr)):.2f} (<= 5)")
        check(abs(np.median(zr)) < 0.5, f"{term}: median z {np.median(zr):+.2f} (no bias beyond half a sigma)")

    # Limits: good units pass; each outlier axis fails on the term the lot
    # generator raised above its limit. The truth decides, not the measured
    # value: every raised term is 1.25x to 4x its limit (N 2.0-3.0e-3 against
    # 1.5e-3, B 1.5-2.0e-2 against 1.2e-2, K 1.2-1.6e-2 against 8e-3), while
    # the untouched terms sit at 0.5-0.67x theirs.
    verdicts = {r["verdict"] for r in good}
    check(verdicts == {"pass"}, f"good units: verdicts {verdicts}")
    limit_of = {"N": 1.5e-3, "B": 1.2e-2, "K": 8.0e-3}
    for u, axes, term, f in OUTLIERS:
        true_value = lot.TRUTH[term] * f
        assert true_value > 1.2 * limit_of[term], "the lot must raise each outlier term clearly above its limit"
        for a in axes:
            row = next(r for r in by_unit["unit_%03d" % u] if r["axis"] == axis_names[a])
            check(row["verdict"] == "fail" and term_col[term] in row["verdict_reason"],
                  f"unit_{u:03d} {axis_names[a]}: {term} truly {true_value:g} (measured {row[term_col[term]]}) vs max "
                  f"{limit_of[term]}: {row['verdict']} ({row['verdict_reason']})")

    # Resumable: killed halfway, run again: the same table, nothing recomputed.
    for how in (signal.SIGKILL, signal.SIGINT):
        out = os.path.join(out_dir, f"resumed-{how.name}.csv")
        journal = out + ".journal"
        p = subprocess.Popen([GYRF, "batch", lot_dir, "--out", out, "--limits", limits] + common,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and p.poll() is None:
            if os.path.exists(journal) and sum(1 for _ in open(journal)) >= (UNITS + len(BAD)) // 2:
                break
            time.sleep(0.01)
        p.send_signal(how)
        _, err = p.communicate()
        finished = sum(1 for _ in open(journal))
        if how == signal.SIGINT:
            check(p.returncode == 130 and "run the same command again" in err,
                  f"SIGINT: exit {p.returncode}, {err.strip()[-160:]!r}")
        check(not os.path.exists(out), f"{how.name} halfway: no table yet, {finished} units in the journal")
        r = run([lot_dir, "--out", out, "--limits", limits] + common[:-1])
        lines = open(journal).read().splitlines()
        files = [json.loads(line)["file"] for line in lines]
        check(len(files) == len(set(files)) == UNITS + len(BAD),
              f"{how.name}: the journal holds each of the {UNITS + len(BAD)} units once ({len(files)} lines): "
              "no finished unit was characterised again")
        check(f"{finished} of {UNITS + len(BAD)} units already in" in r.stderr,
              f"{how.name}: the rerun took {finished} units from the journal")
        check(open(out).read() == open(full).read(), f"{how.name}: the resumed table is the uninterrupted one, byte for byte")

    # The JSON table holds the same rows.
    r = run([lot_dir, "--out", os.path.join(out_dir, "full.json"), "--limits", limits, "--plot", "none"] + common)
    table = json.load(open(os.path.join(out_dir, "full.json")))
    def same_value(j, c):
        return (j is None and c == "") or (j is not None and c != "" and float(c) == j)
    same = len(table["rows"]) == len(rows) and all(
        same_value(j[col], c[col]) and j["verdict"] == c["verdict"] and j["unit"] == c["unit"]
        for j, c in zip(table["rows"], rows) for col in ("noise_density", "bias_instability", "random_walk"))
    check(same and table["lot"]["failed"] == len(BAD), "--out FILE.json: the same rows, with the lot summary")

    # Usage errors: before any unit runs.
    r = run([lot_dir, "--out", os.path.join(out_dir, "x.txt")])
    check(r.returncode == 2 and ".csv or .json" in r.stderr, f"--out x.txt refused: {r.stderr.strip()}")
    bad_limits = os.path.join(tmp, "bad.yaml")
    with open(bad_limits, "w") as f:
        f.write("gyroscope:\n  noise_density: {max: fast}\n")
    r = run([lot_dir, "--out", os.path.join(out_dir, "y.csv"), "--limits", bad_limits])
    check(r.returncode == 2 and "gyroscope.noise_density.max: not a number" in r.stderr, f"bad limits: {r.stderr.strip()}")
    a_csv = os.path.join(lot_dir, "unit_000.csv")
    r = run([a_csv, "--out", os.path.join(out_dir, "z.csv")])
    check(r.returncode == 2 and "not a list" in r.stderr, f"a recording given as the list: {r.stderr.strip()[:160]}")

    # A lot mixing real driver bags (channels gyro_x.., accel_x..) and text
    # units (gx, gy, gz): one statistics group per sensor axis, not one per
    # channel name; --axis-map keeps a name apart when the user says so.
    mixed = os.path.join(tmp, "mixed")
    os.mkdir(mixed)
    bags = [os.path.join(FIXTURES, "bags", "drivers", "usb_250hz.bag"),
            os.path.join(FIXTURES, "bags", "drivers", "drone_50hz.bag"),
            os.path.join(FIXTURES, "bags", "imu_tools", "phidgets_imu_upside_down.bag"),
            os.path.join(FIXTURES, "bags", "imu_tools", "sparkfun_razor.bag")]
    for b in bags:
        shutil.copy(b, mixed)
    planted = {u for u, _, _, _ in OUTLIERS}
    for i in [u for u in range(UNITS) if u not in planted][-6:]:  # six good units, at either scale
        shutil.copy(os.path.join(lot_dir, "unit_%03d.csv" % i), mixed)
    msum = os.path.join(out_dir, "mixed.lot.json")
    r = run([mixed, "--out", os.path.join(out_dir, "mixed.csv"), "--summary", msum, "--plot", "none"] + common)
    summary = json.load(open(msum)) if r.returncode == 0 else {"groups": []}
    mrows = read_rows(os.path.join(out_dir, "mixed.csv")) if r.returncode == 0 else []

    def resolved(sensor, names):  # rows the lot's statistics take: resolved noise densities
        return sum(1 for row in mrows if row["sensor"] == sensor and row["axis"] in names
                   and row["noise_density_resolved"] == "true")

    gyro_nd = [g for g in summary["groups"] if g["sensor"] == "gyroscope" and g["term"] == "noise_density"]
    accel_nd = [g for g in summary["groups"] if g["sensor"] == "accelerometer" and g["term"] == "noise_density"]
    check(r.returncode == 0 and sorted(g["axis"] for g in gyro_nd) == ["x", "y", "z"]
          and all(g["count"] == resolved("gyroscope", ("g" + g["axis"], "gyro_" + g["axis"])) > 6
                  and g["channels"] == sorted(["g" + g["axis"], "gyro_" + g["axis"]]) for g in gyro_nd)
          and sorted(g["axis"] for g in accel_nd) == ["x", "y", "z"]
          and all(g["count"] == resolved("accelerometer", ("accel_" + g["axis"],)) for g in accel_nd),
          "mixed lot (4 real bags, 6 text units): one gyro group per sensor axis holding the bags' gyro_x and the "
          f"text units' gx, accelerometer x, y, z: {[(g['axis'], g['count'], g['channels']) for g in gyro_nd + accel_nd]} "
          f"{r.stderr.strip()[-200:]}")
    r = run([mixed, "--out", os.path.join(out_dir, "mixed2.csv"), "--summary", msum, "--plot", "none",
             "--axis-map", "gx=none"] + common)
    summary = json.load(open(msum)) if r.returncode == 0 else {"groups": []}
    gyro_nd = {g["axis"]: g["count"] for g in summary["groups"]
               if g["sensor"] == "gyroscope" and g["term"] == "noise_density"}
    check(gyro_nd == {"gx": 6, "x": resolved("gyroscope", ("gyro_x",)), "y": resolved("gyroscope", ("gy", "gyro_y")),
                      "z": resolved("gyroscope", ("gz", "gyro_z"))}, f"--axis-map gx=none: gx a group of its own: {gyro_nd}")
    r = run([mixed, "--out", os.path.join(out_dir, "mixed3.csv"), "--plot", "none", "--axis-map", "gx=w"] + common)
    check(r.returncode == 2 and "--axis-map gx=w" in r.stderr, f"--axis-map gx=w refused: {r.stderr.strip()}")

    # Real recordings: the batch's numbers are those of gyrf imu.
    def imu_axes(path, extra):
        out = subprocess.run([GYRF, "imu", path, "--format", "json", "--json", "--quiet"] + extra,
                             capture_output=True, text=True, check=True)
        return {a["axis"]: a for a in json.loads(out.stdout)["axes"]}

    def same_as_imu(rows_of_unit, imu):
        for row in rows_of_unit:
            a = imu[row["axis"]]
            pairs = [(row["noise_density"], a["noise_density"]["value"]),
                     (row["random_walk"], a["random_walk"]["value"]),
                     (row["bias_instability"], a["bias_instability"]["value"])]
            if any(num(x) != y for x, y in pairs):
                return f"{row['axis']}: {pairs}"
        return ""

    mpu = os.path.join(SOURCE_ROOT, "data", "mpu6050-imucal-7min.csv.gz")
    mpu_opts = ["--column", "gx,gy,gz", "--scale", "1/131", "--units", "deg/s"]
    listed = os.path.join(tmp, "real.list")
    with open(listed, "w") as f:
        f.write("# the bundled recording\n" + os.path.abspath(mpu) + "\n")
    r = run([listed, "--out", os.path.join(out_dir, "mpu.csv"), "--plot", "none", "--quiet"] + mpu_opts)
    mrows = read_rows(os.path.join(out_dir, "mpu.csv"))
    diff = same_as_imu(mrows, imu_axes(mpu, mpu_opts)) if r.returncode == 0 and len(mrows) == 3 else r.stderr
    check(not diff, f"the bundled MPU6050 recording: N, K and the bias instability as gyrf imu gives them {diff}")

    extra = os.environ.get("GYRF_EXTRA_DATA", "")
    adis = os.path.join(extra, "adis16405-calgary")
    if not extra or not os.path.isdir(adis):
        print("ok - # SKIP the ADIS16405 lot needs GYRF_EXTRA_DATA set to the folder holding adis16405-calgary/")
        count += 1
    else:
        runs = [os.path.join(adis, f"adis16405_rep{k}_gyro_counts.csv.gz") for k in range(1, 7)]
        with open(listed, "w") as f:
            f.write("\n".join(runs) + "\n")
        adis_opts = ["--column", "gx_count,gy_count,gz_count", "--scale", "0.05", "--units", "deg/s", "--rate", "100"]
        out = os.path.join(out_dir, "adis.csv")
        r = run([listed, "--out", out, "--jobs", "2", "--plot", "none", "--quiet"] + adis_opts)
        arows = read_rows(out)
        check(r.returncode == 0 and len(arows) == 18, f"ADIS16405: 6 runs x 3 axes characterised ({r.stderr.strip()[-120:]})")
        for k, path in enumerate(runs):
            unit_rows = [row for row in arows if row["file"] == path]
            diff = same_as_imu(unit_rows, imu_axes(path, adis_opts))
            check(not diff, f"ADIS16405 run {k + 1}: N, K, bias instability as gyrf imu gives them {diff}")
        published = [line for line in open(os.path.join(adis, "published_adev_rep1_avar.csv")) if not line.startswith("#")]
        pub = list(csv.DictReader(published))
        for axis, col in (("gx_count", "adev_x_dps"), ("gy_count", "adev_y_dps"), ("gz_count", "adev_z_dps")):
            white = float(np.median([float(p[col]) * np.sqrt(float(p["tau_s"])) for p in pub
                                     if float(p["tau_s"]) in (0.16, 0.32, 0.64)])) * np.pi / 180.0
            row = next(row for row in arows if row["file"] == runs[0] and row["axis"] == axis)
            rel = num(row["noise_density"]) / white - 1.0
            check(abs(rel) <= 0.03, f"ADIS16405 run 1 {axis}: N {num(row['noise_density']):.4e} rad/s/sqrt(Hz), "
                                    f"published ADEV x sqrt(tau) {white:.4e}: {100 * rel:+.1f} % (<= 3 %)")
finally:
    shutil.rmtree(tmp, ignore_errors=True)
print(f"1..{count}")
sys.exit(1 if failed else 0)

"""gyrf batch and gyrf.batch on the files they once disagreed on: the same verdict, numbers and message.

Usage: test_agree.py GYRF (PYTHONPATH: the built gyrf package). TAP on stdout.
Needs pandas (python3-pandas); skips without it.

Each file below was read one way by the tool and another by Python before
both went through the library's one reader (gyrf-recording.h): a UTF-8 BOM,
`rate_hz` and `sampling_frequency` preambles, hex floats, a whitespace file
with an `Fs 100` preamble, a trailing separator on every row, a constant
signal, a time column with a gap (Python never reported gaps), a gzip file cut short, an empty file, a binary file, a file name that
is not UTF-8, a ROS 2 bag whose IMU topic has no messages (made here with
SQLite's own library, the rosbag2 schema), a missing file, no sample rate, a
bad column name. For every unit the CLI's table (`gyrf batch --out x.csv`)
and the DataFrame of `gyrf.batch.characterize` must agree: the same status,
the same reason byte for byte (the rate advice names `--rate HZ` on the
command line and `rate=` in Python: that phrase alone differs), every number
equal exactly, and no "internal error". Then the exception classes of the
reader's statuses (ValueError, OSError, gyrf.DataError), bytes and NUL paths,
and `gyrf.read` against `gyrf info` on the empty topic.
"""
import csv
import gzip
import math
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import warnings

try:
    import numpy as np
    import pandas  # noqa: F401 (gyrf.batch.characterize's DataFrame)
except ImportError as e:
    print(f"1..0 # SKIP {e.name} not installed (apt-get install python3-pandas)")
    sys.exit(0)

import gyrf

count = failed = 0


def check(ok, what):
    global count, failed
    count += 1
    failed += not ok
    print(("ok" if ok else "not ok") + f" {count} - " + " | ".join(str(what).splitlines()))


NUMBERS = ("samples", "rate_hz", "hours", "gaps", "noise_density", "noise_density_sigma", "noise_density_upper",
           "bias_instability", "bias_instability_low", "bias_instability_high", "b_coefficient", "random_walk",
           "random_walk_sigma", "random_walk_upper", "fit_median_rel_error", "fit_chi2_per_dof")


def samples(n, seed):
    """White noise plus a slow walk, as a gyro at rest (independent of libgyrf)."""
    rng = np.random.default_rng(seed)
    return 1e-3 * rng.standard_normal(n) + np.cumsum(1e-5 * rng.standard_normal(n))


def write(path, data):
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def make_lot(root):
    """The unit files; returns {unit name: what it probes}."""
    x = samples(6000, 36)
    rows = "".join(f"{v!r}\n" for v in x)
    cases = {
        "bom": ("\ufeffFs,100\ngx\n" + rows, "a UTF-8 BOM before the preamble"),
        "rate_hz": ("rate_hz,100\ngx\n" + rows, "a rate_hz preamble"),
        "sampling_frequency": ("sampling_frequency,100\n" + rows, "a sampling_frequency preamble"),
        "hex": ("Fs,100\n" + "".join(f"{float(v).hex()}\n" for v in x), "hex floats"),
        "whitespace_fs": ("Fs 100\n" + "".join(f"{v!r} {2 * v!r} \n" for v in x), "whitespace with `Fs 100`"),
        "trailing": ("Fs,100\n" + "".join(f"{v!r},{-v!r},\n" for v in x), "a trailing comma on every row"),
        "constant": ("Fs,100\n" + "0.25\n" * 6000, "a constant signal"),
        "no_rate": (rows, "no rate anywhere"),
        "bad_number": ("Fs,100\ngx\n1\n2\n1.2.3\n" + rows, "a cell that is not a number"),
        "empty": ("", "an empty file"),
    }
    for name, (text, _) in cases.items():
        write(os.path.join(root, name + ".csv"), text)
    write(os.path.join(root, "blob.dat"), bytes(range(256)) * 8)
    cases["blob"] = (None, "a binary file")
    # A gzip file cut short: its last complete line is the end.
    whole = gzip.compress(("Fs,100\n" + rows).encode())
    write(os.path.join(root, "cut.csv.gz"), whole[: len(whole) * 2 // 3])
    cases["cut"] = (None, "a gzip file cut short")
    # A name that is not UTF-8 (Latin-1 e-acute).
    write(os.path.join(os.fsencode(root), b"caf\xe9.csv"), "Fs,100\n" + rows)
    cases["caf\ufffd"] = (None, "a file name that is not UTF-8 (U+FFFD in both tables, as JSON and CSV need)")
    make_empty_topic_db3(os.path.join(root, "empty_topic.db3"))
    cases["empty_topic"] = (None, "a ROS 2 bag whose IMU topic has no messages")
    return {k: v[1] for k, v in cases.items()}


def make_empty_topic_db3(path):
    """A ROS 2 SQLite bag (rosbag2's schema) with /imu registered and no message."""
    db = sqlite3.connect(path)
    db.execute("CREATE TABLE topics (id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
               "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)")
    db.execute("INSERT INTO topics VALUES (1, '/imu', 'sensor_msgs/msg/Imu', 'cdr', '')")
    db.execute("CREATE TABLE messages (id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
               "timestamp INTEGER NOT NULL, data BLOB NOT NULL)")
    db.commit()
    db.close()


def cli_table(gyrf_exe, root, tmp, extra=()):
    out = os.path.join(tmp, "cli.csv")
    r = subprocess.run([gyrf_exe, "batch", root, "--out", out, "--units", "rad/s", "--jobs", "1", "--quiet",
                        "--plot", "none", *extra], capture_output=True)
    with open(out, newline="", encoding="utf-8", errors="surrogateescape") as f:
        return list(csv.DictReader(f)), r


def number(v):
    if v is None or v == "":
        return math.nan
    if isinstance(v, str) and v in ("true", "false"):
        return float(v == "true")
    return float(v)


def same_number(a, b):
    a, b = number(a), number(b)
    return (math.isnan(a) and math.isnan(b)) or a == b


def python_reason(text):
    return "" if text is None else text.replace("give rate= (", "give --rate HZ (")


def main():
    gyrf_exe = sys.argv[1]
    tmp = tempfile.mkdtemp(prefix="gyrf-agree-")
    try:
        root = os.path.join(tmp, "lot")
        os.mkdir(root)
        probes = make_lot(root)
        cli, r = cli_table(gyrf_exe, root, tmp)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            py = gyrf.batch.characterize(root, units="rad/s", jobs=1)
        check(r.returncode == 5, f"gyrf batch: exit 5 (five failed units), got {r.returncode}: {r.stderr[-300:]!r}")
        check([row["unit"] for row in cli] == list(py.unit), "the same units and axes in the same order: "
              f"{[row['unit'] for row in cli]} vs {list(py.unit)}")
        by_unit = {}
        for c, (_, p) in zip(cli, py.iterrows()):
            by_unit.setdefault(c["unit"], []).append((c, p))
        for unit, what in probes.items():
            pairs = by_unit.get(unit, [])
            if not pairs:
                check(False, f"{what}: unit {unit!r} in both tables")
                continue
            status = [(c["status"], p.status) for c, p in pairs]
            reasons = [(c["reason"], python_reason(p.reason)) for c, p in pairs]
            numbers_equal = all(same_number(c[k], p[k]) for c, p in pairs for k in NUMBERS)
            agree = all(a == b for a, b in status) and all(a == b for a, b in reasons) and numbers_equal
            internal = any("internal error" in a or "internal error" in b for a, b in reasons)
            check(agree and not internal, f"{what}: {status[0][0]}, the same in both"
                  + (f" ({reasons[0][0]})" if reasons[0][0] else f", N = {pairs[0][0]['noise_density']}")
                  + ("" if agree else f" -- CLI {status} {reasons} / Python differs") + (" internal!" if internal else ""))
        expect_ok = ["bom", "rate_hz", "sampling_frequency", "hex", "whitespace_fs", "trailing", "cut", "caf\ufffd"]
        ok_units = {c["unit"] for c in cli if c["status"] == "ok"}
        check(all(u in ok_units for u in expect_ok), f"read by both: {sorted(expect_ok)} (ok: {sorted(ok_units)})")
        cut_cli = [c["warnings"] for c in cli if c["unit"] == "cut"][0]
        cut_py = py[py.unit == "cut"].warnings.iloc[0]
        check("gzip data end early" in cut_cli and cut_cli == cut_py
              and any("gzip data end early" in str(w.message) for w in caught),
              f"the cut gzip file: the same warning in both tables, and a RuntimeWarning: {cut_py}")
        # The whitespace file's second column, the trailing-comma file's first: 2x and 1x the same samples.
        n_ws = [c for c in cli if c["unit"] == "whitespace_fs"][0]
        n_tr = [c for c in cli if c["unit"] == "trailing"][0]
        check(n_ws["rate_hz"] == "100" and n_tr["rate_hz"] == "100" and n_ws["samples"] == "6000",
              f"`Fs 100` and `Fs,100` give 100 Hz; 6000 samples ({n_ws['rate_hz']}, {n_tr['rate_hz']}, {n_ws['samples']})")

        # A bad column name: the same refusal.
        one = os.path.join(tmp, "one")
        os.mkdir(one)
        shutil.copy(os.path.join(root, "bom.csv"), one)
        cli2, _ = cli_table(gyrf_exe, one, tmp, ["--column", "gz"])
        py2 = gyrf.batch.characterize(one, units="rad/s", columns=["gz"], jobs=1)
        check(cli2[0]["reason"] == py2.reason.iloc[0] and "no column named \"gz\" (columns: gx)" in cli2[0]["reason"],
              f"a bad column: {cli2[0]['reason']!r} in both")

        # A time column with 5 samples lost: the rate and the gap from the one grid, in both.
        gap = os.path.join(tmp, "gap")
        os.mkdir(gap)
        t = np.arange(6000) / 100.0
        t[3000:] += 0.05
        x = samples(6000, 36)
        write(os.path.join(gap, "gappy.csv"), "t,gx\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(t, x)))
        cli3, _ = cli_table(gyrf_exe, gap, tmp, ["--time-column", "t", "--column", "gx"])
        py3 = gyrf.batch.characterize(gap, units="rad/s", columns=["gx"], time_column="t", jobs=1)
        check(cli3[0]["gaps"] == "1" and int(py3.gaps.iloc[0]) == 1
              and all(same_number(cli3[0][k], py3[k].iloc[0]) for k in NUMBERS),
              f"a time column with a gap: {cli3[0]['gaps']} gap at {cli3[0]['rate_hz']} Hz in both")

        # The reader's statuses: one exception class each.
        def raises(what, cls, fn, text):
            try:
                fn()
                check(False, f"{what}: raised nothing")
            except Exception as e:  # noqa: BLE001
                check(type(e) is cls and text in str(e), f"{what}: {type(e).__name__}: {e}")

        read = gyrf.capi.read_text
        raises("missing file", OSError, lambda: read(os.path.join(root, "none.csv"), "", "", "", 1, 1, 1),
               "none.csv: cannot open: No such file or directory")
        raises("binary file", gyrf.DataError, lambda: read(os.path.join(root, "blob.dat"), "", "", "", 1, 1, 1),
               "unknown format")
        raises("bad column", ValueError, lambda: read(os.path.join(root, "bom.csv"), "gz", "", "", 1, 1, 1),
               "no column named")
        raises("not a number", gyrf.DataError, lambda: read(os.path.join(root, "bad_number.csv"), "", "", "", 1, 1, 1),
               'bad_number.csv:5: not a number: "1.2.3"')
        fifo = os.path.join(tmp, "fifo.csv")
        os.mkfifo(fifo)
        raises("a FIFO in a lot", OSError, lambda: read(fifo, "", "", "", 1, 1, 1), "a FIFO, not a regular file")
        raises("a NUL in a path", ValueError, lambda: read(os.path.join(root, "bom.csv\0x"), "", "", "", 1, 1, 1),
               "null")
        by_bytes = gyrf.batch.characterize_unit(os.fsencode(os.path.join(root, "bom.csv")), options=gyrf.batch.Options(
            units="rad/s"))
        by_str = gyrf.batch.characterize_unit(os.path.join(root, "bom.csv"), options=gyrf.batch.Options(units="rad/s"))
        check(by_bytes["rows"] == by_str["rows"], "a bytes path reads the file a str path names")
        nul = gyrf.batch.characterize_unit(os.path.join(root, "bom\0.csv"))
        check(nul["status"] == "failed" and "NUL" in nul["rows"][0]["reason"], f"a NUL in a path: {nul['rows'][0]['reason']}")

        # The empty topic through gyrf.read and gyrf allan: refused by both.
        db3 = os.path.join(root, "empty_topic.db3")
        r = subprocess.run([gyrf_exe, "allan", db3], capture_output=True, text=True)
        try:
            rec = gyrf.read(db3)
            py_text = f"{len(rec)} samples"
        except gyrf.DataError as e:
            py_text = str(e)
        check(r.returncode == 2 and "no messages" in r.stderr and "no messages" in py_text,
              f"an IMU topic with no messages: gyrf allan ({r.stderr.strip()}) and gyrf.read ({py_text})")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"1..{count}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

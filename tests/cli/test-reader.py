#!/usr/bin/env python3
"""The text reader on files of many blocks: every row, in order, and every
fault named by its line however deep in the file it lies.

Usage: test-reader.py GYRF. TAP on stdout. Regular files go through the
reader's block pipeline (several threads, blocks of 4 MiB); standard input
through the line-by-line reader. Both must give the same samples, and the
samples must be the ones the test wrote: the Allan deviation at 1 and 2
samples is computed here with numpy from the values written (any row lost,
repeated or out of order changes it), and the row count from what was
written. Faults are put at known lines.
"""
import gzip
import json
import os
import subprocess
import sys
import tempfile
import zlib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tap_report import finish, report  # noqa: E402

GYRF = sys.argv[1]
# GYRF_TEST_SCALE=small (CI's sanitizer stages): a fifth of every size and
# line number; every file still spans several 2 MiB blocks, and the two faults
# of "two-faults.csv" still lie in different ones.
S = 0.2 if os.environ.get("GYRF_TEST_SCALE") == "small" else 1.0


def sz(k):
    return int(k * S)


tmp = tempfile.mkdtemp(prefix="gyrf-reader.")
rng = np.random.default_rng(11)


def gyrf(*args, stdin=None):
    return subprocess.run([GYRF, *args], stdin=stdin, stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def adev_m(y, m):
    """Overlapping ADEV at averaging factor m (rate samples), from the angle."""
    x = np.concatenate([[0.0], np.cumsum(y)])
    d = x[2 * m:] - 2 * x[m:-m] + x[:-2 * m]
    return np.sqrt(np.mean(d * d) / (2.0 * m * m))


def allan(path, *extra, stdin=None):
    r = gyrf("allan", path, "--rate", "100", "--taus", "0.01,0.02", "--json", *extra, stdin=stdin)
    return r, (json.loads(r.stdout) if r.returncode == 0 else None)


def path_of(name):
    return os.path.join(tmp, name)


# --- One column, 3e6 rows (about 12 blocks), with comments, blank lines, CRLF
# rows, cells the fast path leaves to the general one ("+0.5", " 7 "), and a
# last line without its newline.
n = sz(3_000_000)
y = rng.standard_normal(n)
text = [f"{v!r}" for v in y]
lines = ["# recorder v1", "Fs,100", "rate"]  # preamble and header
special = {}
for i, t in enumerate(text):
    if i % sz(250_000) == 7:
        lines.append("# a comment inside the data")
    if i % 400_003 == 11:
        lines.append("")
    if i % 300_007 == 5:
        t = t + "\r"
    if i == 1_999_999:
        t = "+" + t if not t.startswith("-") else t  # strtod's, not fast_float's
        special["plus"] = i
    lines.append(t)
body = "\n".join(lines)  # no newline after the last row
one = path_of("one.csv")
with open(one, "w") as f:
    f.write(body)
r, j = allan(one)
report(j is not None and j["n"] == n, f"{n} rows read from a regular file (got {j and j['n']})", r.stderr.decode()[-300:])
if j:
    for k, m in enumerate((1, 2)):
        want = adev_m(y, m)
        report(abs(j["dev"][k] / want - 1) < 1e-12, f"ADEV at m = {m}: {j['dev'][k]!r} against numpy's {want!r} from the rows written")
with open(one, "rb") as f:
    r2, j2 = allan("-", stdin=f)
report(j2 is not None and j is not None and j2["dev"] == j["dev"] and j2["n"] == j["n"],
       "standard input (the line reader) gives the same samples", r2.stderr.decode()[-300:])
r = gyrf("info", one, "--json")
report(r.returncode == 0 and json.loads(r.stdout)["rows"] == n and json.loads(r.stdout)["rate_hz_preamble"] == 100,
       "gyrf info: rows and the preamble's rate")

# The same gzipped: inflated by the reading thread.
one_gz = path_of("one.csv.gz")
with gzip.open(one_gz, "wb", compresslevel=1) as f:
    f.write(body.encode())
r, jz = allan(one_gz)
report(jz is not None and j is not None and jz["dev"] == j["dev"] and jz["n"] == n, "the .gz file gives the same samples",
       r.stderr.decode()[-300:])

# A gzip stream cut short: every complete line before the cut, and a warning
# naming the last of them (counted here from the inflated prefix).
raw = open(one_gz, "rb").read()
cut = path_of("cut.csv.gz")
with open(cut, "wb") as f:
    f.write(raw[: len(raw) * 6 // 10])
prefix = zlib.decompressobj(wbits=31).decompress(raw[: len(raw) * 6 // 10])
complete = prefix[: prefix.rfind(b"\n") + 1].decode().split("\n")[:-1]
rows_before = sum(1 for t in complete[3:] if t.strip() and not t.startswith("#"))
r, jc = allan(cut)
report(jc is not None and jc["n"] == rows_before, f"a cut .gz: the {rows_before} rows before the cut (got {jc and jc['n']})",
       r.stderr.decode()[-300:])
report(f"the gzip data end early after line {len(complete)} ".encode() in r.stderr,
       f"... and the warning names line {len(complete)}", r.stderr.decode()[-300:])


# --- Faults deep in the file, named by their line ---------------------------
def with_rows(name, rows, tail=b"\n"):
    path = path_of(name)
    with open(path, "wb") as f:
        f.write(b"\n".join(rows) + tail)
    return path


base = [f"{v!r}".encode() for v in y[:sz(1_500_000)]]


def fault_case(name, changes, want_line, want_text):
    rows = list(base)
    for i, v in changes.items():
        rows[i] = v
    path = with_rows(name, rows)
    r, _ = allan(path)
    msg = r.stderr.decode()
    report(r.returncode != 0 and f"{path}:{want_line}: {want_text}" in msg,
           f"{name}: fails at line {want_line} with {want_text!r}", msg[-300:])


fault_case("bad-number.csv", {sz(1_234_566): b"1.2.3"}, sz(1_234_566) + 1, 'not a number: "1.2.3"')
# Two faults in different blocks: the first in the file wins.
fault_case("two-faults.csv", {sz(1_400_000): b"x", sz(700_000): b"nan"}, sz(700_000) + 1, 'not a finite number: "nan"')
fault_case("nul.csv", {sz(1_000_000) - 1: b"0.5\x000"}, sz(1_000_000), "a NUL byte in the line")
fault_case("long-line.csv", {sz(800_000): b"1" + b" " * (2 << 20)}, sz(800_000) + 1, "line longer than 1 MiB")
rows = list(base)
rows[sz(1_100_000)] = b"   "
path = with_rows("blank.csv", rows)
r, jb = allan(path)
report(jb is not None and jb["n"] == len(base) - 1, "a blank line deep in the file is skipped")

# --- Several columns, some skipped, a time column ---------------------------
m6 = sz(1_000_000)
cols = rng.standard_normal((m6, 5))
t = np.arange(m6) / 100.0
six = path_of("six.csv")
with open(six, "w") as f:
    f.write("t,a,b,c,d,e\n")
    for i in range(m6):
        f.write(f"{t[i]!r},{cols[i, 0]!r},{cols[i, 1]!r},{cols[i, 2]!r},{cols[i, 3]!r},{cols[i, 4]!r}\n")
r = gyrf("allan", six, "--column", "d,b", "--time-column", "t", "--taus", "0.01,", "--json")
ok = r.returncode == 0
if ok:
    out = json.loads(r.stdout)
    axes = out["axes"] if "axes" in out else out
    devs = [a["dev"][0] for a in axes] if isinstance(axes, list) else []
    want = [adev_m(cols[:, 3], 1), adev_m(cols[:, 1], 1)]
    ok = len(devs) == 2 and all(abs(d / w - 1) < 1e-12 for d, w in zip(devs, want))
report(ok, "six columns: d and b (in that order) against numpy, with the time column read", r.stderr.decode()[-300:] + r.stdout.decode()[:300])
rows6 = open(six, "rb").read().split(b"\n")
short = sz(654_321)
rows6[short] = rows6[short].rsplit(b",", 2)[0]  # two fields short
path = with_rows("short-row.csv", rows6[:-1])
r = gyrf("allan", path, "--column", "e", "--json")
report(r.returncode != 0 and f"{path}:{short + 1}: missing column 5 (the row has 4 fields)".encode() in r.stderr,
       "a row two fields short names its line and the column", r.stderr.decode()[-300:])
finish()

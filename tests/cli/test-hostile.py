"""Hostile files against the readers, `gyrf batch` and `gyrf imu` (issue 35):
one check or more per item of the attack, each asserting the behaviour that
replaced the crash, hang, overwrite or silent result. The crafted bags are in
tests/fixtures/hostile (written by the formats' reference writers, then
patched where the attack is in the index: see gen/); the ROS 2 folders, FIFOs,
symlinks and SQLite databases are made here (the sqlite3 module is SQLite's
own library).

usage: test-hostile.py GYRF_EXECUTABLE SOURCE_ROOT (PYTHONPATH: the gyrf module)"""
import csv
import hashlib
import json
import os
import resource
import shutil
import signal
import sqlite3
import struct
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from tap_report import finish, report  # noqa: E402

GYRF, ROOT = sys.argv[1], sys.argv[2]
HOSTILE = os.path.join(ROOT, "tests", "fixtures", "hostile")
BAGS = os.path.join(ROOT, "tests", "fixtures", "bags")
work = tempfile.mkdtemp(prefix="gyrf-hostile-")


def run(*args, timeout=60, cwd=None, preexec=None, stdin=None):
    """(exit status or 'timeout', stdout, stderr, seconds)."""
    t0 = time.monotonic()
    try:
        p = subprocess.run([GYRF, *args], capture_output=True, timeout=timeout, cwd=cwd, preexec_fn=preexec,
                           stdin=stdin if stdin is not None else subprocess.DEVNULL)
        return p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace"), \
            time.monotonic() - t0
    except subprocess.TimeoutExpired:
        return "timeout", "", "", time.monotonic() - t0


def clean_exit(rc, err):
    """No crash, no sanitizer report, no internal error."""
    return isinstance(rc, int) and rc >= 0 and "runtime error" not in err and "internal error" not in err and \
        "AddressSanitizer" not in err


def check(desc, result, want_rc, needles=(), max_s=None, absent=()):
    rc, out, err, s = result
    ok = rc == want_rc and all(n in out + err for n in needles) and clean_exit(rc, err) and \
        not any(a in out + err for a in absent) and (max_s is None or s < max_s)
    report(ok, desc, f"rc {rc} in {s:.1f} s (want {want_rc}{'' if max_s is None else ', under %g s' % max_s}); "
                     f"wanted {needles}, not {absent}\nstdout: {out[-1500:]}\nstderr: {err[-1500:]}")
    return ok


def h(name):
    return os.path.join(HOSTILE, name)


def sha(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


# ---- db3 files (made here) ---------------------------------------------------
def cdr_stamped(sec, nsec, x, y, z, int64_sec=False):
    """CDR of {Header{Time{sec, nanosec}, frame_id "imu"}, Vector3}."""
    if int64_sec:
        b = struct.pack("<HH", 1, 0) + struct.pack("<qI", sec, nsec) + struct.pack("<I", 4) + b"imu\0"
    else:
        b = struct.pack(">HH", 1, 0)[:0] + b"\x00\x01\x00\x00" + struct.pack("<iI", sec, nsec) + struct.pack("<I", 4) + b"imu\0"
    while (len(b) - 4) % 8:
        b += b"\0"
    return b + struct.pack("<3d", x, y, z)


STAMPED = ("std_msgs/Header header\ngeometry_msgs/Vector3 angular_velocity\n===\nMSG: std_msgs/Header\n"
           "builtin_interfaces/Time stamp\nstring frame_id\n===\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
           "===\nMSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n")


def make_db3(path, topics, messages, definitions=None, view=False):
    """topics: (id, name, type); messages: (topic_id, t_ns, data); definitions: {type: text}."""
    if os.path.exists(path):
        os.remove(path)
    db = sqlite3.connect(path)
    db.execute("CREATE TABLE topics (id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
               "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)")
    for tid, name, typ in topics:
        db.execute("INSERT INTO topics VALUES (?, ?, ?, 'cdr', '')", (tid, name, typ))
    if view:
        # A messages that never ends: a recursive view (item 5).
        db.execute("CREATE VIEW messages AS WITH RECURSIVE r(id, topic_id, timestamp, data) AS "
                   "(SELECT 1, 1, 0, x'00' UNION ALL SELECT id + 1, 1, timestamp + 1, data FROM r) SELECT * FROM r")
    else:
        db.execute("CREATE TABLE messages (id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
                   "timestamp INTEGER NOT NULL, data BLOB NOT NULL)")
        db.executemany("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)", messages)
    if definitions:
        db.execute("CREATE TABLE message_definitions (id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL, "
                   "encoding TEXT NOT NULL, encoded_message_definition TEXT NOT NULL, type_description_hash TEXT NOT NULL)")
        for typ, text in definitions.items():
            db.execute("INSERT INTO message_definitions (topic_type, encoding, encoded_message_definition, "
                       "type_description_hash) VALUES (?, 'ros2msg', ?, '')", (typ, text))
    db.commit()
    db.close()


def stamped_messages(n, topic_id=1, t0=1000, spike_at=None):
    import random
    rnd = random.Random(35)
    out = []
    for i in range(n):
        g = 5.0 if i == spike_at else rnd.gauss(0.0, 1e-3)
        out.append((topic_id, t0 * 10**9 + i * 10**7, cdr_stamped(t0 + i // 100, (i % 100) * 10**7, g, 2e-3, -1e-3)))
    return out


good_db = os.path.join(work, "good.db3")
make_db3(good_db, [(1, "/imu", "a/msg/Stamped")], stamped_messages(400), {"a/msg/Stamped": STAMPED})

# ---- 1: 50,000 chained types -------------------------------------------------
chain = "a/T0 t\n" + STAMPED + "".join("===\nMSG: a/T%d\na/T%d t\n" % (i, i + 1) for i in range(50000)) + \
    "===\nMSG: a/T50000\nuint8 v\n"
chain_db = os.path.join(work, "chain50k.db3")
make_db3(chain_db, [(1, "/imu", "a/msg/Chain")], stamped_messages(20), {"a/msg/Chain": chain})
for f in [h("chain50k.bag"), h("chain50k.mcap"), chain_db]:
    name = os.path.basename(f)
    check(f"1: {name}: info lists it, no crash", run("info", f), 0, ["/imu"])
    check(f"1: {name}: allan refuses the definition by name", run("allan", f), 2, [f, "definition of", "limit"])
    check(f"1: {name}: imu refuses it", run("imu", f, "--out", work, "--quiet"), 2, ["definition of"])
try:
    import gyrf
    try:
        gyrf.read(h("chain50k.bag"))
        report(False, "1: Python gyrf.read raises on chain50k.bag")
    except Exception as e:  # noqa: BLE001
        report("definition of" in str(e), "1: Python gyrf.read raises a clear error on chain50k.bag", str(e))
    lot = os.path.join(work, "lot1")
    os.makedirs(lot)
    shutil.copy(h("chain50k.bag"), lot)
    shutil.copy(good_db, lot)
    import warnings
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rec = gyrf.read(h("chunkinfo0.bag"))
    report(len(rec) == 1000 and any("943 messages" in n for n in rec.notes) and
           any("943 messages" in str(w.message) for w in caught),
           "13: Python gyrf.read: 1000 of 1000, the count mismatch in .notes and as a warning", str(rec.notes))
    frame = gyrf.batch.characterize([lot], jobs=1)
    status = dict(zip(frame["unit"], frame["status"]))
    report(status.get("chain50k") == "failed" and status.get("good") == "ok",
           "1: gyrf.batch.characterize keeps the lot: the chain a failed row, the good unit ok", str(status))
except ImportError:
    report(True, "1, 13: Python gyrf.read and gyrf.batch # SKIP the gyrf module is not built")
lot = os.path.join(work, "lot1cli")
os.makedirs(lot)
shutil.copy(h("chain50k.mcap"), lot)
shutil.copy(good_db, lot)
r = run("batch", lot, "--out", os.path.join(work, "lot1.csv"), "--plot", "none", "--quiet")
rows = list(csv.DictReader(open(os.path.join(work, "lot1.csv")))) if os.path.exists(os.path.join(work, "lot1.csv")) else []
report(r[0] == 1 and {x["unit"]: x["status"] for x in rows} == {"chain50k": "failed", "good": "ok"},
       "1: gyrf batch: the chain is one failed row, the lot finishes", f"rc {r[0]} {r[2][-600:]}")

# ---- 2, 3: arrays of empty types; exponential types --------------------------
r = run("info", "--json", h("empty_arrays.bag"), timeout=60)
check("2: arrays of 1000^3 empty types: read in seconds", r, 0, ['"samples": 200'], max_s=20)
t0 = time.monotonic()
before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
r = run("allan", h("diamond40.bag"), timeout=60)
check("3: 40 types of two fields each: refused fast", r, 2, ["truncated message"], max_s=20)
rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
report(rss < 1_500_000, "3: ... with bounded memory (peak RSS of the children under 1.5 GB)", f"{rss} KiB")

# ---- 4: inflation bombs ------------------------------------------------------
for f in ["bomb_bz2.bag", "bomb_zstd.mcap"]:
    check(f"4: {f}: the inflation budget stops it (was 58 s / 23 s)", run("info", h(f), timeout=120), 2,
          ["budget", "256 MiB + 128 times"], max_s=30)

# ---- 5: a recursive view -----------------------------------------------------
view_db = os.path.join(work, "view.db3")
make_db3(view_db, [(1, "/imu", "a/msg/Stamped")], [], {"a/msg/Stamped": STAMPED}, view=True)
check("5: messages as a recursive view: refused", run("info", view_db, timeout=30), 2,
      ["messages is a view, not a table"], max_s=10)

# ---- 6: ROS 2 folders --------------------------------------------------------
def folder(name, files, meta_extra=""):
    d = os.path.join(work, name)
    os.makedirs(d, exist_ok=True)
    lines = "".join(f"    - {f}\n" for f in files)
    with open(os.path.join(d, "metadata.yaml"), "w") as m:
        m.write("rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
                f"  relative_file_paths:\n{lines}{meta_extra}")
    return d


d = os.path.join(work, "meta_zero")
os.makedirs(d)
os.symlink("/dev/zero", os.path.join(d, "metadata.yaml"))
check("6: metadata.yaml -> /dev/zero: refused as a device", run("info", d, timeout=30), 2, ["a device"], max_s=10)
d = os.path.join(work, "meta_fifo")
os.makedirs(d)
os.mkfifo(os.path.join(d, "metadata.yaml"))
check("6: metadata.yaml a FIFO: refused", run("info", d, timeout=30), 2, ["a FIFO"], max_s=10)
d = folder("db3_fifo", ["x.db3"])
os.mkfifo(os.path.join(d, "x.db3"))
check("6: a FIFO named .db3: refused", run("info", d, timeout=30), 2, ["x.db3", "a FIFO"], max_s=10)
fifo = os.path.join(work, "plain.db3")
os.mkfifo(fifo)
check("6: a FIFO named .db3 given directly: refused", run("info", fifo, timeout=30), 2, ["a FIFO"], max_s=10)
outside = os.path.join(work, "outside")
os.makedirs(outside)
shutil.copy(good_db, os.path.join(outside, "secret.db3"))
d = folder("dotdot", ["../outside/secret.db3"])
check("6: ../ in relative_file_paths: refused", run("info", d), 2, ["leads outside the bag folder"])
d = folder("linkout", ["in.db3"])
os.symlink(os.path.join(outside, "secret.db3"), os.path.join(d, "in.db3"))
check("6: a listed symlink leading out: refused", run("info", d), 2, ["outside the bag folder"])
d = folder("repeated", ["good.db3"] * 5000)
shutil.copy(good_db, d)
r = run("info", "--json", d)
ok = r[0] == 0
if ok:
    topic = json.loads(r[1])["topics"][0]
    ok = topic["messages"] == 400 and topic["samples"] == 400 and abs(topic["stamps"]["rate_hz"] - 100.0) < 0.01
report(ok, "6: a file listed 5,000 times is read once (400 samples at 100 Hz)", r[1][-800:] + r[2][-400:])

# ---- 7: batch: a FIFO unit, the time limit -----------------------------------
lot = os.path.join(work, "lot7")
os.makedirs(lot)
os.mkfifo(os.path.join(lot, "unit.csv"))
shutil.copy(good_db, lot)
r = run("batch", lot, "--out", os.path.join(work, "lot7.csv"), "--plot", "none", "--quiet", timeout=120)
rows = list(csv.DictReader(open(os.path.join(work, "lot7.csv")))) if os.path.exists(os.path.join(work, "lot7.csv")) else []
fifo_row = [x for x in rows if x["unit"] == "unit"]
report(r[0] == 1 and fifo_row and "a FIFO" in fifo_row[0]["reason"],
       "7: a FIFO named unit.csv in a lot: a failed row, the batch finishes", f"rc {r[0]} {rows[:1]} {r[2][-400:]}")
lot = os.path.join(work, "lot7b")
os.makedirs(lot)
# Timing on a loaded sanitizer run moves by 2x or more, so the limit keeps a
# wide margin on both sides: 2.5x the fast unit's own time (measured alone
# through a one-unit batch, an upper bound), at least 0.5 s; the slow unit a
# text file sized, from the per-line cost measured here on two smaller files,
# to take 2.5x the limit or more. --jobs 1: the units do not share the cores.
alone_good = os.path.join(work, "lot7b-good")
os.makedirs(alone_good)
shutil.copy(good_db, alone_good)
t0 = time.monotonic()
run("batch", alone_good, "--out", os.path.join(work, "lot7b-good.csv"), "--plot", "none", "--quiet",
    "--units", "rad/s", "--jobs", "1", timeout=120)
good_time = time.monotonic() - t0
limit = round(max(2.5 * good_time, 0.5), 3)
chunk = "".join("%.6f\n" % (1e-3 * ((i * 7919) % 1000 - 500)) for i in range(10_000))


def text_unit(path, lines):
    with open(path, "w") as f:
        f.write("Fs,1000\ngx\n")
        f.write(chunk * (lines // 10_000))


cost = []
for lines in (200_000, 1_000_000):
    text_unit(os.path.join(work, "calibrate.csv"), lines)
    t0 = time.monotonic()
    run("allan", os.path.join(work, "calibrate.csv"), "--units", "rad/s")
    cost.append(time.monotonic() - t0)
per_line = max((cost[1] - cost[0]) / 800_000, 1e-9)
start = max(cost[0] - 200_000 * per_line, 0.0)
# 4x the limit: the per-line cost is measured once, and a load that eases after it (the
# package stage beside the suite in CI) makes the unit faster than measured.
lines = int(min(max((4.0 * limit - start) / per_line, 1e6), 3e7)) // 10_000 * 10_000
text_unit(os.path.join(lot, "long.csv"), lines)
expected = start + lines * per_line
shutil.copy(good_db, lot)
r = run("batch", lot, "--out", os.path.join(work, "lot7b.csv"), "--plot", "none", "--quiet", "--units", "rad/s",
        "--jobs", "1", "--unit-timeout", str(limit), timeout=300)
rows = list(csv.DictReader(open(os.path.join(work, "lot7b.csv")))) if os.path.exists(os.path.join(work, "lot7b.csv")) else []
slow = [x for x in rows if x["unit"] == "long"]
report(r[0] == 1 and slow and "--unit-timeout" in slow[0]["reason"] and
       {x["status"] for x in rows if x["unit"] == "good"} == {"ok"},
       f"7: --unit-timeout {limit:.3f} (the fast unit alone {good_time:.3f} s, the slow one of {lines} lines about "
       f"{expected:.1f} s): the slow unit a failed row naming the limit, the other ok",
       f"rc {r[0]} {[(x['unit'], x['status'], x['reason']) for x in rows]} {r[2][-400:]}")
os.remove(os.path.join(lot, "long.csv"))
os.remove(os.path.join(work, "calibrate.csv"))
r = run("batch", "--help")
report("--unit-timeout" in r[1] and "600" in r[1], "7: --unit-timeout is documented in the help, default 600 s", r[1][-600:])

# ---- 8: journal lines of the wrong types -------------------------------------
lot = os.path.join(work, "lot8")
os.makedirs(lot)
shutil.copy(good_db, lot)
out8 = os.path.join(work, "lot8.csv")
r = run("batch", lot, "--out", out8, "--plot", "none", "--quiet")
lines = open(out8 + ".journal").read().splitlines()
entry = json.loads(lines[0])
bad = []
for field, value in [("rows", {"a": 1}), ("rows", [1, 2]), ("file", 7), ("curves", "x"), ("size", "big"),
                     ("options", None), ("noise_density", "abc"), ("unit", {"x": 1})]:
    e = json.loads(json.dumps(entry))
    if field in ("noise_density", "unit"):
        e["rows"][0][field] = value  # a row's number as text, a row's name as an object
    else:
        e[field] = value
    bad.append(json.dumps(e))
with open(out8 + ".journal", "w") as f:
    f.write("\n".join(bad) + "\n")
r = run("batch", lot, "--out", out8, "--plot", "none")
check("8: journal lines whose fields have the wrong types: warned, the unit runs again", r, 0,
      ["not a journal entry", "1 units (0 from the journal)"])

# ---- 9: a symlink planted at the temp name -----------------------------------
lot = os.path.join(work, "lot9")
os.makedirs(lot)
shutil.copy(good_db, lot)
victim = os.path.join(work, "victim.txt")
open(victim, "w").write("precious\n")
out9 = os.path.join(work, "t.csv")
os.symlink(victim, out9 + ".tmp")
r = run("batch", lot, "--out", out9, "--plot", "none", "--quiet")
report(r[0] == 0 and open(victim).read() == "precious\n" and not os.path.islink(out9) and os.path.isfile(out9),
       "9: t.csv.tmp a symlink: its target untouched, t.csv a regular file", f"rc {r[0]} {r[2][-300:]}")
leftovers = [f for f in os.listdir(work) if f.startswith("t.csv.") and f not in ("t.csv.tmp", "t.csv.journal")]
report(not leftovers, "9: no temp file left beside the table", str(leftovers))

# ---- 10: formula cells -------------------------------------------------------
lot = os.path.join(work, "lot10")
os.makedirs(lot)
for lead in ["=cmd", "+sum", "-neg", "@at"]:
    shutil.copy(good_db, os.path.join(lot, lead + ".db3"))
out10 = os.path.join(work, "lot10.csv")
r = run("batch", lot, "--out", out10, "--plot", "none", "--quiet")
units = sorted({x["unit"] for x in csv.DictReader(open(out10))}) if os.path.exists(out10) else []
report(r[0] == 0 and units == ["'+sum", "'-neg", "'=cmd", "'@at"],
       "10: unit names led by = + - @ are written as text ('=cmd)", f"rc {r[0]} {units}")
raw = open(out10).read() if os.path.exists(out10) else ""
report(all(("\n" + c) not in raw and ("," + c) not in raw for c in "=+@"),
       "10: no cell of the CSV starts with = + @", raw[:300])

# ---- 11: imu --out with a file size limit ------------------------------------
out11 = os.path.join(work, "imu11")
os.makedirs(out11)
r = run("imu", good_db, "--out", out11, "--quiet")
before = {f: sha(os.path.join(out11, f)) for f in os.listdir(out11)}
ok = r[0] == 0 and len(before) >= 5


def fsize_limit():
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (2048, 2048))


# Another recording (its files would differ), written under a 2 KiB file size limit.
r2 = run("imu", os.path.join(BAGS, "imu_zstd.mcap"), "--out", out11, "--quiet", preexec=fsize_limit)
after = {f: sha(os.path.join(out11, f)) for f in os.listdir(out11)}
report(ok and r2[0] == 1 and after == before and "cannot write" in r2[2],
       "11: imu --out failing on a file size limit: exit 1, the earlier five files whole and unchanged, no temp left",
       f"rc {r[0]}, {r2[0]} {r2[2][-400:]}\nbefore {sorted(before)}\nafter {sorted(after)}")

# ---- 12: journal write errors; two batches on one --out -----------------------
lot = os.path.join(work, "lot12")
os.makedirs(lot)
for i in range(6):
    shutil.copy(good_db, os.path.join(lot, f"u{i}.db3"))
out12 = os.path.join(work, "lot12.csv")


def journal_limit():
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (6000, 6000))


r = run("batch", lot, "--out", out12, "--plot", "none", "--jobs", "1", preexec=journal_limit)
check("12: a journal that cannot be written: exit 1 with the reason", r, 1, ["cannot write the journal", "File too large"],
      absent=["was killed"])
report(not [f for f in os.listdir(work) if f.startswith("lot12.csv.") and f != "lot12.csv.journal"],
       "12: no temp file left", str(os.listdir(work)))
os.remove(out12 + ".journal")
lot = os.path.join(work, "lot12b")
os.makedirs(lot)
with open(os.path.join(lot, "a.csv"), "w") as f:
    f.write("Fs,1000\ngx\n" + "".join("%.6f\n" % (1e-3 * ((i * 7919) % 1000 - 500)) for i in range(400_000)))
# The other batch: this process holding the journal's lock as a running batch does.
import fcntl  # noqa: E402
with open(out12 + ".journal", "a") as held:
    fcntl.flock(held, fcntl.LOCK_EX)
    r = run("batch", lot, "--out", out12, "--plot", "none", "--quiet", "--units", "rad/s")
check("12: a second batch on the same --out is refused while the first holds it", r, 1, ["another gyrf batch is writing"])
r = run("batch", lot, "--out", out12, "--plot", "none", "--quiet", "--units", "rad/s")
check("12: ... and runs once it is free", r, 0)

# ---- 13: counts the index and summary contradict -----------------------------
r = run("info", "--json", h("misassigned.mcap"))
t = json.loads(r[1])["topics"][0] if r[0] == 0 else {}
report(t.get("samples") == 200 and any("chunk index lists none" in n for n in t.get("notes", [])),
       "13: MCAP chunk index misassigning a chunk: 200 of 200 read, the chunk named in info's notes", r[1][-900:] + r[2])
r = run("info", "--json", h("chunkinfo0.bag"))
t = json.loads(r[1])["topics"][0] if r[0] == 0 else {}
report(t.get("samples") == 1000 and any("943 messages" in n and "1000 were read" in n for n in t.get("notes", [])),
       "13: ROS 1 chunk info of count 0: 1000 of 1000 read, both counts said", r[1][-900:] + r[2])
r = run("allan", h("chunkinfo0.bag"))
check("13: ... and allan warns with both numbers", r, 0, ["warning", "943", "1000 were read"])
dup_db = os.path.join(work, "dup.db3")
msgs = stamped_messages(800)
make_db3(dup_db, [(1, "/imu", "a/msg/Stamped"), (2, "/imu", "a/msg/Stamped")],
         [(2 if i % 8 == 0 else 1, t_ns, d) for i, (_, t_ns, d) in enumerate(msgs)], {"a/msg/Stamped": STAMPED})
r = run("info", "--json", dup_db)
t = json.loads(r[1])["topics"] if r[0] == 0 else []
report(len(t) == 1 and t[0]["messages"] == 800 and t[0].get("samples") == 800,
       "13: a db3 with two topic rows of one name: one topic, 800 of 800 read", r[1][-600:] + r[2][-300:])
r = run("info", "--json", h("stats_max.mcap"))
t = json.loads(r[1])["topics"] if r[0] == 0 else []
report([x["messages"] for x in t if x["name"] == "/imu"] == [200],
       "17: an MCAP statistics count of 2^64-1: counted instead (200)", r[1][-600:])

# ---- 14: stamps beyond int64 spans -------------------------------------------
check("14: MCAP receive times past 2^63 ns: refused, not read as going back", run("allan", h("logtime_2e63.mcap")), 2,
      ["beyond the int64 range"], absent=["go back", "went back"])
wide = ("std_msgs/Header header\ngeometry_msgs/Vector3 angular_velocity\n===\nMSG: std_msgs/Header\n"
        "builtin_interfaces/Time stamp\nstring frame_id\n===\nMSG: builtin_interfaces/Time\nint64 sec\nuint32 nanosec\n"
        "===\nMSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n")
wide_db = os.path.join(work, "wide.db3")
make_db3(wide_db, [(1, "/imu", "a/msg/Wide")],
         [(1, s * 10**9, cdr_stamped(s, 0, 0.0, 0.0, 0.0, int64_sec=True)) for s in [-4_700_000_000, 0, 4_700_000_000]],
         {"a/msg/Wide": wide})
for cmd in (["info"], ["info", "--json"], ["allan"]):
    r = run(*cmd, wide_db)
    report(clean_exit(r[0], r[2]) and r[0] in (0, 2) and "go back" not in r[2],
           f"14: header stamps and receive times spanning 9.4e18 ns: {' '.join(cmd)} without overflow", f"rc {r[0]} {r[2][-500:]}")

# ---- 15: a symlink loop in a lot ---------------------------------------------
lot = os.path.join(work, "lot15")
os.makedirs(os.path.join(lot, "sub"))
shutil.copy(good_db, lot)
os.symlink("..", os.path.join(lot, "sub", "up"))
os.symlink(os.path.join(lot, "good.db3"), os.path.join(lot, "alias.db3"))
out15 = os.path.join(work, "lot15.csv")
r = run("batch", lot, "--out", out15, "--plot", "none")
units = {x["unit"] for x in csv.DictReader(open(out15))} if os.path.exists(out15) else set()
report(r[0] == 0 and len(units) == 1 and "symlink loop" in r[2] and "the same file" in r[2],
       "15: a lot with sub/up -> .. and an alias: one unit, the loop and the alias said", f"rc {r[0]} {units} {r[2][-600:]}")

# ---- 16: quoted header cells -------------------------------------------------
q = os.path.join(work, "quoted.csv")
with open(q, "w") as f:
    f.write('Fs,100\n"gx","gy","gz"\n' + "".join(f'{1e-3 * (i % 7)},{-1e-3 * (i % 5)},{2e-3 * (i % 3)}\n' for i in range(5000)))
r = run("info", "--json", q)
report(r[0] == 0 and json.loads(r[1])["columns"] == ["gx", "gy", "gz"], '16: header "gx","gy","gz" read as gx, gy, gz',
       r[1][:300] + r[2])
check('16: --column gy finds the quoted header cell', run("allan", q, "--column", "gy", "--units", "rad/s"), 0)

# ---- 17: names -----------------------------------------------------------------
r = run("info", "--json", h("names.bag"))
ok = r[0] == 0
topics = json.loads(r[1])["topics"] if ok else []
longest = [t for t in topics if t["name"].startswith("/long")]
report(ok and any("\ufffd" in t["type"] for t in topics), "17: info --json on a Latin-1 type name: valid JSON (U+FFFD)",
       r[1][-500:] + r[2][-300:])
report(len(longest) == 1 and longest[0].get("samples") == 300,
       "17: a 305-byte topic name: info reads it (300 samples), as allan does", json.dumps(longest)[:500])
r = run("info", h("names.bag"))
report(r[0] == 0 and "\x1b" not in r[1] and "\\x1b[31mRED" in r[1], "17: an ESC sequence in a topic name is shown escaped",
       repr(r[1][:400]))
r = run("allan", h("names.bag"), "--topic", "/nope")
report(r[0] == 2 and "\x1b" not in r[2] and "\\x1b" in r[2], "17: ... in messages too", repr(r[2][:400]))

# ---- 18: messages that fit the input -------------------------------------------
d = folder("missing", ["gone.db3"])
check("18: a listed .db3 that is missing: 'No such file', where it is listed", run("info", d), 2,
      ["gone.db3", "No such file or directory", "listed in"], absent=["empty file"])
d = folder("dirdb3", ["x.db3"])
os.makedirs(os.path.join(d, "x.db3"))
check("18: a directory named .db3: said so", run("info", d), 2, ["a directory, not a regular file"], absent=["empty file"])
lim = os.path.join(work, "limits.yaml")
open(lim, "w").write("gyroscope:\n  {a: 1}: 2\n")
lot = os.path.join(work, "lot18")
os.makedirs(lot)
shutil.copy(good_db, lot)
check("18: a limits file with a non-scalar key: exit 2 naming the file and line",
      run("batch", lot, "--out", os.path.join(work, "lot18.csv"), "--limits", lim, "--plot", "none"), 2,
      [lim + ":2", "not a name"], absent=["yaml-cpp"])
check("18: a type containing itself: said so", run("allan", h("self_type.bag")), 2, ["contains itself"],
      absent=["no topic holds an IMU reading ("])
spike_db = os.path.join(work, "spike.db3")
make_db3(spike_db, [(1, "/imu", "a/msg/Stamped")], stamped_messages(3000, spike_at=6), {"a/msg/Stamped": STAMPED})
r = run("identify", spike_db, "--column", "gyro_x", "--max-order", "2")
check("18: a bag's samples are messages, not lines", r, 0, ["at message 7"], absent=["at line"])
check("18: a one-message bag: the rate from its stamps, not an Fs preamble", run("allan", h("one_message.bag")), 2,
      ["comes from its stamps"], absent=["Fs preamble"])

shutil.rmtree(work, ignore_errors=True)
finish()

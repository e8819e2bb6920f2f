#!/usr/bin/env python3
"""Nothing lost, nothing invented: write errors, hostile text, killed recorders.

Usage: test-faults.py GYRF. TAP on stdout. Every expectation comes from the
input the test writes itself (rows it put in, bytes it broke on purpose).
"""
import gzip
import json
import os
import random
import signal
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tap_report import finish, report  # noqa: E402
import tempfile
import time

GYRF = sys.argv[1]
tmp = tempfile.mkdtemp(prefix="gyrf-faults.")




def gyrf(*args, stdout=subprocess.PIPE, **kw):
    return subprocess.run([GYRF, *args], stdout=stdout, stderr=subprocess.PIPE, **kw)


def write(name, data):
    path = os.path.join(tmp, name)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
    return path


random.seed(5)
values = [random.gauss(0, 1) for _ in range(2000)]
plain = write("plain.csv", "Fs,100\nrate\n" + "".join(f"{v!r}\n" for v in values))

# --- Output that does not arrive is a failure ----------------------------
with open("/dev/full", "w") as full:
    for args in (["identify", plain, "--quiet"], ["allan", plain], ["allan", plain, "--csv"], ["allan", plain, "--json"],
                 ["filter", plain, "--method", "kf", "--ar", "0.5", "--q", "1", "--r", "1", "--quiet"],
                 ["simulate", "--ar", "0.5", "--q", "1", "--r", "1", "--n", "10"]):
        r = gyrf(*args, stdout=full)
        report(r.returncode != 0 and b"No space left on device" in r.stderr,
               f"{args[0]} {' '.join(args[2:3])} onto /dev/full: nonzero exit and the reason", r.stderr.decode()[-200:])
# SIGPIPE ignored: a closed pipe is an error too.
p = subprocess.Popen([GYRF, "simulate", "--ar", "0.5", "--q", "1", "--r", "1", "--n", "2000000"], stdout=subprocess.PIPE,
                     stderr=subprocess.PIPE, preexec_fn=lambda: signal.signal(signal.SIGPIPE, signal.SIG_IGN))
p.stdout.read(100)
p.stdout.close()
err = p.stderr.read()
p.wait()
report(p.returncode != 0 and b"Broken pipe" in err, "SIGPIPE ignored, reader gone: nonzero exit, 'Broken pipe'", err.decode()[-200:])
# record onto a full device: stops at once with the reason.
r = gyrf("record", plain, "--out", "/dev/full", "--duration", "5s")
report(r.returncode == 1 and b"No space left on device" in r.stderr and b"rows" in r.stderr,
       "record --out /dev/full: exit 1 with the reason and the rows written", r.stderr.decode())

# --- Hostile text ---------------------------------------------------------
r = gyrf("allan", write("nul.csv", b"Fs,100\nx\n1\n2\x00\n3\n" + b"4\n" * 100))
report(r.returncode == 2 and b"nul.csv:4: a NUL byte" in r.stderr, "a NUL byte: an error naming the line", r.stderr.decode())
bom = write("bom.csv", "\ufeffFs,100\nrate\n" + "".join(f"{v!r}\n" for v in values))
o = json.loads(gyrf("allan", bom, "--json").stdout or "{}")
report(o.get("n") == len(values) and o.get("rate_hz") == 100, f"a UTF-8 BOM before the Fs preamble: rate and all {len(values)} samples kept")
bom2 = write("bom2.csv", "\ufeffgx\n" + "".join(f"{v!r}\n" for v in values))
r = gyrf("allan", bom2, "--column", "gx", "--rate", "100", "--json")
report(r.returncode == 0 and json.loads(r.stdout)["n"] == len(values), "a BOM before the header: the column name is found", r.stderr.decode())
bom3 = write("bom3.csv", "\ufeff" + "".join(f"{v!r}\n" for v in values))
r = gyrf("allan", bom3, "--rate", "100", "--json")
report(r.returncode == 0 and json.loads(r.stdout)["n"] == len(values), "a BOM before the first sample: the sample is kept", r.stderr.decode())
r = gyrf("allan", write("hole.csv", "a,b\n1,\n2,3\n" + "4,5\n" * 50), "--rate", "100")
report(r.returncode == 2 and b"hole.csv:2: an empty cell in the first data row" in r.stderr,
       "an empty cell in the first data row is refused, not read as a header", r.stderr.decode())
latin = write("latin.csv", b"Fs,100\ng\xe9x\n" + "".join(f"{v!r}\n" for v in values).encode())
r = gyrf("allan", latin, "--json")
report(r.returncode == 0 and "\ufffd" in json.loads(r.stdout)["column"], "a non-UTF-8 header: JSON with U+FFFD, no internal error",
       r.stderr.decode())
long_line = write("long.csv", b"x\n" + b"1" * (3 << 20) + b"\n")
r = gyrf("allan", long_line, "--rate", "100")
report(r.returncode == 2 and b"long.csv:2: line longer than 1 MiB" in r.stderr and len(r.stderr) < 300,
       "a 3 MB line: a short error naming the line", r.stderr.decode()[:300])
bad_cell = write("cell.csv", "x\n1\n" + "z" * 100000 + "\n")
r = gyrf("allan", bad_cell, "--rate", "100")
report(r.returncode == 2 and len(r.stderr) < 300 and b"cell.csv:3: not a number" in r.stderr,
       "a 100 kB bad cell: the message quotes 40 characters of it", r.stderr.decode()[:300])

r = gyrf("allan", write("huge.csv", "x\n" + "".join(f"{v * 1e200!r}\n" for v in values)), "--rate", "100")
report(r.returncode == 2 and b"huge.csv:2:" not in r.stderr and b"beyond +-1e150" in r.stderr and b"line 2" in r.stderr,
       "values of 1e200: refused with the range named (no inf/nan deviations)", r.stderr.decode())
r = gyrf("allan", plain, "--column", "18446744073709551615")
report(r.returncode == 2 and b"internal error" not in r.stderr, "--column 18446744073709551615: a clear error", r.stderr.decode())

# --- A recording cut short ------------------------------------------------
gz = os.path.join(tmp, "cut.csv.gz")
with gzip.open(gz, "wt") as f:
    f.write("Fs,100\nrate\n" + "".join(f"{v!r}\n" for v in values))
data = open(gz, "rb").read()
cut = write("cut-short.csv.gz", data[: len(data) * 2 // 3])
r = gyrf("allan", cut, "--json")
n = json.loads(r.stdout)["n"] if r.returncode == 0 else 0
report(r.returncode == 0 and b"end early" in r.stderr and 0 < n < len(values),
       f"a truncated gzip: {n} complete rows read, with a warning", r.stderr.decode())
# kill -9 of a 100 Hz recording after 10 s: all but the last flush interval (1 s) readable by gyrf.
src = write("src.csv", "Fs,100\nrate\n" + "".join(f"{random.gauss(0, 1)!r}\n" for _ in range(3000)))
out = os.path.join(tmp, "killed.csv.gz")
# The bound comes from what the test saw, not from a nominal start-up: the
# first flush (the file's first bytes) marks 1 s of recording; killed 9 s
# later, at least 100 rows per second recorded before the last flush.
p = subprocess.Popen([GYRF, "record", src, "--out", out, "--quiet"])
deadline = time.monotonic() + 60
while time.monotonic() < deadline and not (os.path.exists(out) and os.path.getsize(out) > 0):
    time.sleep(0.01)
first_flush = time.monotonic()
time.sleep(9)
killed = time.monotonic()
p.kill()
p.wait()
r = gyrf("allan", out, "--column", "rate", "--json")
n = json.loads(r.stdout)["n"] if r.returncode == 0 else 0
want = int(100 * (killed - first_flush))  # the seconds after the first flush, less the last interval, plus the first
report(n >= want, f"kill -9 {killed - first_flush:.1f} s after the first flush at 100 Hz: {n} rows readable by gyrf "
       f"(>= {want}: all but the last 1 s flush interval)", r.stderr.decode())

# --- Live sources: signals, silence, deadlines ----------------------------
import pty
import struct
import threading


def fake_iio(name, index=0, long_name=None):
    """A gyro in a fake sysfs tree (buffer0/ layout, le:s16 x, y, z at 100 Hz)
    and a FIFO standing in for its /dev node."""
    root = os.path.join(tmp, f"iio-{name}")
    dev = os.path.join(root, "sys", f"iio:device{index}")
    os.makedirs(os.path.join(dev, "buffer0"), exist_ok=True)
    os.makedirs(os.path.join(root, "dev"), exist_ok=True)
    files = {"name": long_name or name, "sampling_frequency": "100", "in_anglvel_scale": "0.001",
             "buffer0/enable": "0", "buffer0/length": "2"}
    for i, a in enumerate("xyz"):
        files[f"in_anglvel_{a}_raw"] = "0"
        files[f"buffer0/in_anglvel_{a}_en"] = "0"
        files[f"buffer0/in_anglvel_{a}_index"] = str(i)
        files[f"buffer0/in_anglvel_{a}_type"] = "le:s16/16>>0"
    for f, text in files.items():
        with open(os.path.join(dev, f), "w") as fh:
            fh.write(text + "\n")
    fifo = os.path.join(root, "dev", f"iio:device{index}")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    return f"iio:{index}?sysfs={root}/sys&dev={root}/dev", fifo


def feed_fifo(fifo, seconds, stop):
    """Writes one scan every 10 ms for `seconds` (or until stop is set)."""
    fd = os.open(fifo, os.O_WRONLY)
    k = 0
    t0 = time.monotonic()
    while not stop.is_set() and time.monotonic() - t0 < seconds:
        try:
            os.write(fd, struct.pack("<hhh", k % 1000, -k % 1000, 7))
        except BrokenPipeError:
            break
        k += 1
        time.sleep(0.01)
    os.close(fd)


for sig in (signal.SIGINT, signal.SIGTERM):
    for cmd in ("record", "live"):
        uri, fifo = fake_iio(f"sig{int(sig)}{cmd}")
        stop = threading.Event()
        th = threading.Thread(target=feed_fifo, args=(fifo, 30, stop))
        th.start()
        out = os.path.join(tmp, f"sig{int(sig)}-{cmd}.csv")  # a fresh file: rows counted are this run's
        args = [GYRF, cmd, uri] + (["--out", out] if cmd == "record" else ["--method", "kf", "--ar", "0.5", "--q", "1", "--r", "1"])
        p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        # The signal once more than 20 rows are out (not after a fixed time:
        # under ASan on a busy machine the start alone can take a second):
        # record's file as it flushes, live's stdout as it is read here.
        lines = []
        reader = threading.Thread(target=lambda: lines.extend(p.stdout)) if cmd == "live" else None
        if reader:
            reader.start()
        t0 = time.monotonic()
        while time.monotonic() - t0 < 30 and p.poll() is None:
            done = len(lines) - 1 if reader else \
                (len(open(out).read().splitlines()) - 3 if os.path.exists(out) else 0)
            if done > 20:
                break
            time.sleep(0.05)
        waited = time.monotonic() - t0
        p.send_signal(sig)
        try:
            _, se = p.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            _, se = p.communicate()
        if reader:
            reader.join()
        stop.set()
        th.join()
        rows = (len(open(out).read().splitlines()) - 3) if cmd == "record" else len(lines) - 1
        summary = b"recorded" in se if cmd == "record" else True
        report(p.returncode == 0 and rows > 20 and summary and b"Interrupted" not in se,
               f"{cmd} on IIO, {signal.Signals(sig).name} after {waited:.1f} s (more than 20 rows out): exit 0, {rows} rows",
               se.decode()[-300:])

# A device that sends nothing: --duration is wall-clock time, and a silence
# longer than --no-data-timeout is an error with a message; no busy loop.
uri, fifo = fake_iio("silent")
holder = os.open(fifo, os.O_RDWR)  # a writer that never writes (no hang-up)
t0 = time.monotonic()
r = gyrf("record", uri, "--out", os.path.join(tmp, "silent.csv"), "--duration", "2s", timeout=30)
wall = time.monotonic() - t0
report(r.returncode == 0 and wall < 8, f"record --duration 2s on a silent IIO device: ends after {wall:.1f} s, exit 0",
       r.stderr.decode())
t0 = time.monotonic()
usage0 = os.times()
r = gyrf("record", uri, "--out", os.path.join(tmp, "silent2.csv"), "--no-data-timeout", "1.5s", timeout=30)
usage1 = os.times()
cpu = usage1.children_user + usage1.children_system - usage0.children_user - usage0.children_system
report(r.returncode == 1 and b"no data for 1.5 s" in r.stderr and cpu < 1.0,
       f"--no-data-timeout 1.5s on a silent device: exit 1 with the reason, {cpu:.2f} s of CPU (no busy loop)",
       r.stderr.decode())
os.close(holder)
master, slave = pty.openpty()
r = gyrf("record", f"serial:{os.ttyname(slave)}?proto=ascii", "--out", os.path.join(tmp, "silent3.csv"), "--duration",
         "1s", timeout=30)
report(r.returncode == 0, "record --duration 1s on a silent serial port: ends, exit 0", r.stderr.decode())
os.close(master)
os.close(slave)

# A serial sender that writes 10 lines every 100 ms: one stamp per sample,
# and the recording reads back by its time stamps at the sender's rate.
# A timing test on a shared machine: when the first 4 s recording misses,
# it is taken once more (the CI's package stage compiles beside this suite;
# a 5.2 % miss was seen there once in three runs), and each attempt is said.
import termios, tty  # noqa: E401,E402


def serial_bursts(attempt):
    master, slave = pty.openpty()
    tty.setraw(slave)
    stop = threading.Event()
    sent = []  # the sender's own send times (monotonic s): the rate the recording must show

    def bursts():
        k = 0
        while not stop.is_set():
            os.write(master, "".join(f"{(k + i) % 17},0.5,-0.5\n" for i in range(10)).encode())
            sent.append(time.monotonic())
            k += 10
            time.sleep(0.1)

    th = threading.Thread(target=bursts)
    th.start()
    rec = os.path.join(tmp, f"bursts{attempt}.csv")
    r = gyrf("record", f"serial:{os.ttyname(slave)}?proto=ascii", "--out", rec, "--duration", "4s", timeout=30)
    stop.set()
    th.join()
    lines = open(rec).read().splitlines()
    stamps = [float(l.split(",")[0]) for l in lines if l and l[0].isdigit()]
    distinct = len(set(stamps))
    a = gyrf("allan", rec, "--time-column", "t", "--column", "x", "--json")
    rate = json.loads(a.stdout)["rate_hz"] if a.returncode == 0 else 0
    # Not the nominal 100 Hz: the sender's sleeps overshoot on a loaded machine,
    # and then its samples are fewer. The truth is the sender's own time line:
    # the least-squares slope of its send times against the burst index, 10
    # samples a burst (its median interval is not: under load the sender falls
    # behind by tens of ms many times over, a slower rate and no gap). A stall of
    # the sender over 2.5 intervals (0.8 s was seen in CI while packages were
    # installed beside the suite) is a hole the tool takes out as a gap, so the
    # index skips the bursts that would have fit in it.
    index, k = [], 0
    for i, s_t in enumerate(sent):
        if i:
            step = s_t - sent[i - 1]
            k += round(step / 0.1) if step > 0.25 else 1
        index.append(k)
    sender_rate = 10 / statistics.linear_regression(index, sent).slope if len(sent) > 2 else float("nan")
    os.close(master)
    os.close(slave)
    ok = r.returncode == 0 and len(stamps) > 300 and distinct == len(stamps) and abs(rate / sender_rate - 1) < 0.05
    what = (f"serial bursts (attempt {attempt}): {len(stamps)} samples, {distinct} distinct stamps, read back at "
            f"{rate:.1f} Hz (the sender's send times: {sender_rate:.1f} Hz)")
    return ok, what, (r.stderr + a.stderr).decode()[-300:]


ok, what, err = serial_bursts(1)
if not ok:
    print(f"# {what}: missed, taken once more", flush=True)
    ok, what, err = serial_bursts(2)
report(ok, what, err)

# --- Time jumps: bounded work, counted in steps ----------------------------
rows = ["t,gx"] + [f"{k / 10!r},{random.gauss(0, 1)!r}" for k in range(100)] + \
       [f"{1e12 + k / 10!r},{random.gauss(0, 1)!r}" for k in range(100)]
jump = write("jump.csv", "\n".join(rows) + "\n")
r = gyrf("filter", jump, "--time-column", "t", "--column", "gx", "--ar", "0.9", "--q", "0.01", "--r", "0.1", timeout=60)
report(r.returncode == 0 and len(r.stdout.splitlines()) == 201 and b"no collapse in 200 steps" in r.stderr
       and b"1 gap longer than the model's memory restarted" in r.stderr,
       "filter over a 1e12 s time jump: 200 filter steps, the gap one restart from the prior", r.stderr.decode()[-400:])

# --- Hostile sysfs ---------------------------------------------------------
uri, _ = fake_iio("long", 3, long_name="g" * 80)
root = uri.split("sysfs=")[1].split("&")[0]
r = gyrf("devices", "--sysfs", root, "--json")
d = json.loads(r.stdout) if r.returncode == 0 else [{}]
report(d[0].get("source") == "iio:3" and d[0].get("name", "").endswith("..."),
       "devices: an 80-character name is marked as cut and the device offered by number", r.stdout.decode()[:200])
r = gyrf("devices", "--sysfs", os.path.join(tmp, "no-such-sysfs"))
report(r.returncode == 2 and b"No such file" in r.stderr, "devices --sysfs on a missing folder: exit 2 with the reason",
       r.stderr.decode())

# --- Numbers out of range: a clear message, never an internal error --------
for args, expect in (
        (["simulate", "--n", "-1"], b"--n: Value -1 not in range"),
        (["simulate", "--r", "nan", "--n", "3"], b"--r must be a finite number"),
        (["simulate", "--ar", "1.5", "--n", "3"], b"not stationary"),
        (["simulate", "--ar", "2,-1", "--n", "3"], b"not stationary"),
        (["simulate", "--seed", "18446744073709551615", "--n", "2"], b"--seed: Value"),
        (["filter", plain, "--rate", "nan", "--method", "kf", "--ar", "0.5", "--q", "1", "--r", "1"], b"--rate: must be a finite"),
        (["mc", "--n", "1000000000000", "--methods", "kf"], b"--n: Value"),
        (["mc", "--particles", "1e300", "--runs", "1", "--n", "10", "--methods", "pf"], b"--particles: integers 1..1e15"),
        (["live", plain, "--calibrate", "abc"], b"--calibrate abc"),
        (["allan", plain, "--taus", "99999999999999"], b"points per decade must be 1..1000")):
    r = gyrf(*args)
    report(r.returncode == 2 and expect in r.stderr and b"internal error" not in r.stderr and len(r.stderr) < 400,
           f"{' '.join(a if len(a) < 30 else '...' for a in args)}: exit 2, {expect.decode()}", r.stderr.decode())
# mc with runs too large for memory: the worker's failure is the command's error.
if "ASAN_OPTIONS" in os.environ:  # AddressSanitizer reserves terabytes of address space: no RLIMIT_AS
    report(True, "mc --n 9e8 under a 4 GiB limit # SKIP under AddressSanitizer")
else:
    r = gyrf("mc", "--n", "900000000", "--runs", "2", "--methods", "kf", "--quiet",
             preexec_fn=lambda: __import__("resource").setrlimit(__import__("resource").RLIMIT_AS, (4 << 30, 4 << 30)))
    report(r.returncode == 1 and b"out of memory" in r.stderr,
           "mc --n 9e8 under a 4 GiB limit: exit 1, out of memory (no abort)", r.stderr.decode())
# Repeated taus: one row each.
r = gyrf("allan", plain, "--taus", "0.1,0.1,0.02", "--csv")
taus = [l.split(",")[0] for l in r.stdout.decode().splitlines()[1:]]
report(r.returncode == 0 and taus == ["0.02", "0.1"] and b"1 repeated tau" in r.stderr,
       "--taus with a repeat: each tau once, in order, said on stderr", r.stdout.decode()[:200])

# --- A file-size limit (ulimit -f 20 KiB): every output says it is incomplete
def fsize_limit():
    import resource
    resource.setrlimit(resource.RLIMIT_FSIZE, (20 << 10, 20 << 10))


big = write("big.csv", "Fs,100\nrate\n" + "".join(f"{random.gauss(0, 1)!r}\n" for _ in range(6000)))
with open(os.path.join(tmp, "limited.csv"), "w") as fout:
    r = gyrf("filter", big, "--method", "kf", "--ar", "0.5", "--q", "1", "--r", "1", "--quiet", stdout=fout,
             preexec_fn=fsize_limit)
report(r.returncode == 1 and b"File too large" in r.stderr and b"incomplete" in r.stderr,
       "filter output past ulimit -f: exit 1, 'File too large', output named incomplete", r.stderr.decode())
png = os.path.join(tmp, "limited.png")
r = gyrf("allan", big, "--plot", png, preexec_fn=fsize_limit, stdout=subprocess.DEVNULL)
report(r.returncode == 1 and not os.path.exists(png) and b"incomplete file was removed" in r.stderr,
       "--plot past ulimit -f: exit 1, the cut PNG removed", r.stderr.decode())
r = gyrf("record", big, "--rate", "100000", "--out", os.path.join(tmp, "limited.csv.gz"), "--quiet", preexec_fn=fsize_limit)
report(r.returncode == 1 and b"File too large" in r.stderr and b"rows before it are complete" in r.stderr,
       "record past ulimit -f: exit 1 at once with the reason", r.stderr.decode())

finish()

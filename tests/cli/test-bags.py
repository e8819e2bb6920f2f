"""Bags through the tool and the Python binding, checked against sources
independent of libgyrf:

 - the values the formats' reference writers recorded (tests/fixtures/bags/
   expected/*.csv): `gyrf allan BAG --json` deviations equal numpy's
   overlapping Allan deviation of those values (the closed form, computed
   here), for every format; gyrf.read() returns them bit for bit;
 - `gyrf info --json`: counts, the gap the generator cut, the stamps it made
   go back and repeat;
 - bad bags: exit status 2 and a message naming the file and the offset or
   the topics;
 - accelerometer noise terms: a six-axis CSV generated here by numpy from the
   continuous model (white noise of a known VRW, flicker of a known bias
   instability) read with --accel-column: N (m/s/sqrt(h)) and B (m/s^2) within
   3 sigma of the truth.

usage: test-bags.py GYRF SOURCE_ROOT BUILD_ROOT
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from noise_generator import flicker  # noqa: E402  (the numpy-checked generator)

GYRF, ROOT, BUILD = sys.argv[1], sys.argv[2], sys.argv[3]
BAGS = os.path.join(ROOT, "tests", "fixtures", "bags")
failures = []
checks = 0


def check(ok, what):
    global checks
    checks += 1
    print(("ok %d - " % checks if ok else "not ok %d - " % checks) + what.replace("\n", " | "))
    if not ok:
        failures.append(what)


def run(*args):
    return subprocess.run([GYRF, *args], capture_output=True, text=True)


def expected(name):
    rows = np.loadtxt(os.path.join(BAGS, "expected", name + ".csv"), delimiter=",", skiprows=1, dtype=object)
    stamps = np.array([int(s) for s in rows[:, 0]], dtype=np.int64)
    values = np.array([[float(v) for v in r[2:8]] for r in rows])
    return stamps, values


def oadev(x, m):
    """Overlapping Allan deviation of rate samples at m samples per tau (NIST SP 1065 eq. 15)."""
    c = np.concatenate(([0.0], np.cumsum(x)))
    d = c[2 * m:] - 2 * c[m:-m] + c[:-2 * m]
    return np.sqrt(np.sum(d * d) / (2.0 * m * m * len(d)))


# 1. Every format: the deviations of the values the writer wrote.
cases = [("imu_plain.mcap", "", "imu_1000"), ("imu_zstd.mcap", "", "imu_1000"), ("imu_lz4.mcap", "", "imu_1000"),
         ("imu_unindexed.mcap", "", "imu_1000"), ("imu_none.bag", "", "ros1_imu_1000"),
         ("imu_bz2.bag", "", "ros1_imu_1000"), ("imu_lz4.bag", "", "ros1_imu_1000"),
         ("rosbag2_iron", "", "rosbag2.imu"), ("rosbag2_humble", "", "rosbag2.imu"),
         ("custom.mcap", "/vectornav/imu", "custom.bundle"), ("ros1_custom.bag", "/vectornav/imu", "ros1_custom.bundle"),
         ("two_imus.mcap", "/imu0/data", "two_imus.imu0")]
for file, topic, exp in cases:
    _, values = expected(exp)
    args = ["allan", os.path.join(BAGS, file), "--column", "gyro_z,accel_y", "--json", "--quiet"]
    if topic:
        args += ["--topic", topic]
    r = run(*args)
    if r.returncode != 0:
        check(False, "%s: gyrf allan exit %d: %s" % (file, r.returncode, r.stderr.strip()))
        continue
    out = json.loads(r.stdout)
    worst = 0.0
    for axis, col in zip(out["axes"], (2, 4)):
        for tau, dev in zip(axis["taus"], axis["dev"]):
            m = int(round(tau * axis["rate_hz"]))
            worst = max(worst, abs(dev / oadev(values[:, col], m) - 1.0))
    check(worst < 1e-9, "%s%s: OADEV of gyro_z and accel_y equals numpy's of the written values (worst %.1e)"
          % (file, " " + topic if topic else "", worst))
    check(out["axes"][0]["units"] == "rad/s" and out["axes"][1]["units"] == "m/s^2",
          "%s: channel units rad/s and m/s^2 (%s, %s)" % (file, out["axes"][0]["units"], out["axes"][1]["units"]))

# 2. gyrf info: counts, the cut gap, stamps back and repeated.
r = run("info", os.path.join(BAGS, "two_imus.mcap"), "--json")
info = json.loads(r.stdout) if r.returncode == 0 else {"topics": []}
topics = {t["name"]: t for t in info["topics"]}
check(info.get("format") == "MCAP" and [t["name"] for t in info["topics"]] == ["/imu0/data", "/imu1/data", "/gyro", "/status"],
      "info: MCAP with its four topics in order")
imu0 = topics.get("/imu0/data", {}).get("stamps", {})
check(imu0.get("gaps") == 1 and imu0.get("missing_samples") == 10 and abs(imu0.get("rate_hz", 0) - 400) < 0.01,
      "info: /imu0/data at 400 Hz with one gap of 10 samples (%s)" % imu0)
imu1 = topics.get("/imu1/data", {}).get("stamps", {})
check(imu1.get("out_of_order") == 1 and imu1.get("duplicates") == 1, "info: /imu1/data: 1 stamp back, 1 repeated")
check(topics.get("/status", {}).get("holds_imu") is False and topics.get("/gyro", {}).get("holds_imu") is True,
      "info: /status holds no IMU reading, /gyro (Vector3Stamped) does")

# 3. Bad input: exit 2, the file named, and where.
tmp = tempfile.mkdtemp()
try:
    def corrupt(name, change):
        with open(os.path.join(BAGS, name), "rb") as f:
            data = bytearray(f.read())
        data = change(data)
        path = os.path.join(tmp, "bad%d-%s" % (len(os.listdir(tmp)), name))
        with open(path, "wb") as f:
            f.write(data)
        return path

    bad = [
        (corrupt("imu_plain.mcap", lambda d: d[: len(d) * 2 // 3]), [], "truncated"),
        (corrupt("imu_none.bag", lambda d: d[: len(d) // 2]), [], "truncated"),
        (corrupt("imu_plain.mcap", lambda d: d[: len(d) // 3] + bytes([d[len(d) // 3] ^ 0x40]) + d[len(d) // 3 + 1:]), [],
         "chunk CRC mismatch"),
        (os.path.join(BAGS, "two_imus.mcap"), ["--topic", "/nope"], "no topic /nope; the bag has:"),
        (os.path.join(BAGS, "two_imus.mcap"), [], "2 sensor_msgs/Imu topics"),
        (os.path.join(BAGS, "two_imus.mcap"), ["--topic", "/status"], "std_msgs/msg/String"),
        (corrupt("imu_plain.mcap", lambda d: bytearray()), [], "empty file"),
        (os.path.join(BAGS, "empty.mcap"), [], "an empty bag"),
        (os.path.join(BAGS, "ros1_empty.bag"), [], "an empty bag"),
    ]
    for path, extra, needle in bad:
        r = run("allan", path, "--quiet", *extra)
        check(r.returncode == 2 and needle in r.stderr and path in r.stderr,
              "bad input %s %s: exit 2 naming the file and \"%s\" (got %d: %s)"
              % (os.path.basename(path), " ".join(extra), needle, r.returncode, r.stderr.strip()[:160]))
    check("offset " in run("allan", bad[0][0], "--quiet").stderr, "a truncated MCAP names the offset")

    # 4. Python: gyrf.read() bit for bit, with the stamps exact in ns.
    env = dict(os.environ, PYTHONPATH=os.path.join(BUILD, "bindings", "python"),
               LD_LIBRARY_PATH=os.path.join(BUILD, "src"))
    # gyrf.capi, not gyrf: without the binding built, an empty build folder
    # named gyrf still imports (as a namespace package).
    probe = subprocess.run([sys.executable, "-c", "import gyrf.capi"], env=env, capture_output=True)
    if probe.returncode != 0:
        checks += 1
        print("ok %d - # SKIP Python binding not built" % checks)
    else:
        code = r"""
import sys, numpy as np, gyrf
for path, topic, exp in [("imu_lz4.mcap", None, "imu_1000"), ("imu_bz2.bag", None, "ros1_imu_1000"),
                         ("rosbag2_iron", None, "rosbag2.imu"), ("two_imus.mcap", "/gyro", "two_imus.gyro")]:
    rows = np.loadtxt(sys.argv[1] + "/expected/" + exp + ".csv", delimiter=",", skiprows=1, dtype=object)
    t, gyro, accel = rec = gyrf.read(sys.argv[1] + "/" + path, topic=topic)
    ok = (rec.t_ns.tolist() == [int(s) for s in rows[:, 0]]
          and np.array_equal(gyro, np.array([[float(v) for v in r[2:5]] for r in rows]))
          and (accel is None) == (topic == "/gyro")
          and (accel is None or np.array_equal(accel, np.array([[float(v) for v in r[5:8]] for r in rows]))))
    print(path, "ok" if ok else "MISMATCH")
"""
        r = subprocess.run([sys.executable, "-c", code, BAGS], env=env, capture_output=True, text=True)
        check(r.returncode == 0 and "MISMATCH" not in r.stdout and r.stdout.count("ok") == 4,
              "gyrf.read(): stamps to the ns and values bit for bit (%s)" % (r.stdout + r.stderr).strip().replace("\n", "; "))

    # 5. Accelerometer noise terms from a six-axis CSV (--accel-column).
    rate, n = 100.0, 1 << 19
    # White noise dominant at the shortest taus, so the discrete flicker's
    # excess there (its one-sample Allan variance is 0.64 B^2, not the
    # continuous 0.44 B^2) is 0.05 % of it; the floor from about 10 s on.
    vrw, bias = 0.06, 5e-4  # m/s/sqrt(h), m/s^2 (about 51 micro-g)
    rng = np.random.default_rng(20261215)
    n_base = vrw / 60.0  # m/s^2 * sqrt(s)
    cols = []
    for axis in range(3):  # gyro: white noise only (rad/s)
        cols.append(1e-4 * np.sqrt(rate) * rng.standard_normal(n))
    for axis in range(3):
        cols.append(n_base * np.sqrt(rate) * rng.standard_normal(n) + flicker(n, bias, rng) + (9.80665 if axis == 2 else 0.0))
    csv = os.path.join(tmp, "six_axis.csv")
    np.savetxt(csv, np.column_stack(cols), delimiter=",", header="gx,gy,gz,ax,ay,az", comments="", fmt="%.10e")
    r = run("allan", csv, "--rate", "100", "--column", "gx", "--units", "rad/s", "--accel-column", "ax,ay,az",
            "--json", "--quiet")
    axes = json.loads(r.stdout)["axes"] if r.returncode == 0 else []
    check(len(axes) == 4, "six-axis CSV: one gyro and three accelerometer axes analysed (%s)" % r.stderr.strip()[:100])
    for a in axes[1:]:
        fit = a["noise"]["fit"]
        nz = (fit["N"]["value"] - vrw) / fit["N"]["sigma"]
        bz = (fit["B"]["value"] - bias) / fit["B"]["sigma"] if fit["B"]["sigma"] else float("inf")
        check(a["units"] == "m/s^2" and fit["N"]["unit"] == "m/s/sqrt(h)" and fit["B"]["unit"] == "m/s^2",
              "%s: units m/s^2, VRW in m/s/sqrt(h), B in m/s^2" % a["column"])
        check(abs(nz) < 3 and abs(bz) < 3,
              "%s: VRW %.4g +- %.2g m/s/sqrt(h) (truth %g, z %+.2f), B %.4g +- %.2g m/s^2 (truth %g, z %+.2f)"
              % (a["column"], fit["N"]["value"], fit["N"]["sigma"], vrw, nz, fit["B"]["value"], fit["B"]["sigma"], bias, bz))
        mg = a["noise"]["bias_instability"].get("value_micro_g")
        check(mg is not None and abs(mg * 9.80665e-6 / a["noise"]["bias_instability"]["value"] - 1) < 1e-12,
              "%s: datasheet bias instability also in micro-g (%s)" % (a["column"], mg))
finally:
    shutil.rmtree(tmp)

print("1..%d" % checks)
sys.exit(1 if failures else 0)

#!/usr/bin/env python3
"""PX4 ULog logs through the commands: gyrf info, gyrf imu, gyrf allan, and
gyrf.read in Python, on PX4's own logs (tests/fixtures/ulog, from pyulog's
test suite) against what the reference readers read from them
(expected/*.pyulog.json, *.foxglove.json).

Usage: test-ulog.py GYRF SOURCE_ROOT. TAP on stdout. Needs numpy.
- gyrf info lists every IMU topic instance the readers see, with its count;
- gyrf imu on the log's sensor_combined gives the numbers gyrf imu gives on a
  text file of the same samples as pyulog reads them (stamps to the
  microsecond): the log path adds nothing and loses nothing;
- a log cut short reads to its last whole message and says so; a corrupt
  one exits 2 naming the file and the offset.
"""
import json
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np  # noqa: F401 (the text file's columns)
except ImportError as e:
    print(f"1..0 # SKIP {e.name} not installed (apt-get install python3-numpy)")
    sys.exit(0)

GYRF, ROOT = sys.argv[1], sys.argv[2]
FIX = os.path.join(ROOT, "tests", "fixtures", "ulog")
count = failed = 0


def check(ok, what):
    global count, failed
    count += 1
    failed += not ok
    print(("ok" if ok else "not ok") + f" {count} - " + " | ".join(str(what).splitlines()))


def run(*args):
    return subprocess.run([GYRF, *args], capture_output=True, text=True)


small = os.path.join(FIX, "sample_log_small.ulg")
ref = json.load(open(os.path.join(FIX, "expected", "sample_log_small.pyulog.json")))

# gyrf info: the IMU topic instances with their counts.
r = run("info", small)
listed = {}
for line in r.stdout.splitlines():
    parts = line.split()
    if len(parts) >= 4 and parts[1].startswith("px4/") and parts[3] == "samples":
        listed[parts[0]] = int(parts[2])
imu_kinds = ("sensor_combined", "sensor_gyro", "sensor_accel", "vehicle_imu", "sensor_gyro_fifo", "sensor_accel_fifo")
expected = {(n if m == 0 else f"{n}/{m}"): c for n, m, c, _, _ in ref["subscriptions"] if n in imu_kinds}
check(r.returncode == 0 and listed == expected, f"gyrf info: the IMU topics and their counts as pyulog reads them "
                                                f"({len(listed)} topics: {sorted(listed)})")
check("dropped data 1 times (30 ms" in r.stdout + r.stderr, "gyrf info: the log's dropout said")

# gyrf imu: the log against a text file of pyulog's values.
with tempfile.TemporaryDirectory() as tmp:
    sc = ref["topics"]["sensor_combined/0"]
    csv = os.path.join(tmp, "sensor_combined.csv")
    with open(csv, "w") as f:
        f.write("t_s,gx,gy,gz,ax,ay,az\n")
        for i in range(len(sc["timestamp"])):
            # Stamps in us: printed exactly as decimal seconds.
            us = sc["timestamp"][i]
            f.write(f"{us // 1000000}.{us % 1000000:06d}," + ",".join(
                repr(sc[k][i]) for k in ("gyro_rad[0]", "gyro_rad[1]", "gyro_rad[2]", "accelerometer_m_s2[0]",
                                         "accelerometer_m_s2[1]", "accelerometer_m_s2[2]")) + "\n")
    from_log = run("imu", small, "--format", "json", "--json", "--quiet")
    from_text = run("imu", csv, "--time-column", "t_s", "--column", "gx,gy,gz", "--units", "rad/s",
                    "--accel-column", "ax,ay,az", "--format", "json", "--json", "--quiet")
    ok = from_log.returncode == 0 and from_text.returncode == 0
    worst, pairs = 0.0, 0
    if ok:
        a, b = json.loads(from_log.stdout), json.loads(from_text.stdout)
        ok = abs(a["rate_hz"] - b["rate_hz"]) <= 1e-9 * b["rate_hz"] and a["samples"] == b["samples"]
        for x, y in zip(a["axes"], b["axes"]):
            for term in ("noise_density", "random_walk", "bias_instability"):
                u, v = x[term]["value"], y[term]["value"]
                worst = max(worst, abs(u - v) / abs(v) if v else (0.0 if u == v else float("inf")))
                pairs += 1
            dx, dy = x["allan"]["dev"], y["allan"]["dev"]
            worst = max([worst] + [abs(p - q) / q for p, q in zip(dx, dy) if p and q])
    check(ok and pairs == 18 and worst <= 1e-12,
          f"gyrf imu on the ULog's sensor_combined = gyrf imu on a text file of pyulog's values "
          f"(6 axes, N, K, bias instability and every deviation within {worst:.2g} relative) "
          f"{(from_log.stderr + from_text.stderr).strip()[-200:]}")

    # A chosen instance, and a wrong one listing the log's topics.
    r = run("allan", small, "--topic", "vehicle_imu/1", "--column", "gyro_z", "--json")
    check(r.returncode == 0 and json.loads(r.stdout).get("taus"), f"gyrf allan --topic vehicle_imu/1 ({r.stderr.strip()[-150:]})")
    r = run("imu", small, "--topic", "sensor_gyro/7", "--out", tmp)
    check(r.returncode == 2 and "sensor_gyro/2" in r.stderr and "vehicle_imu" in r.stderr,
          f"--topic sensor_gyro/7: refused, the log's IMU topics listed ({r.stderr.strip()[:120]})")

    # Cut short, and corrupt.
    data = open(small, "rb").read()
    cut = os.path.join(tmp, "cut.ulg")
    with open(cut, "wb") as f:
        f.write(data[: len(data) * 2 // 3])
    r = run("info", cut)
    check(r.returncode == 0 and "cut at offset" in r.stdout + r.stderr,
          f"a log cut at 2/3: read to its last whole message, said ({r.returncode})")
    bad = bytearray(data)
    at = len(data) // 2
    while not (bad[at + 2] == ord("D") and bad[at] > 5):  # a data message's header
        at += 1
    bad[at + 3], bad[at + 4] = 0xEE, 0x7F  # its msg_id: never subscribed
    corrupt = os.path.join(tmp, "corrupt.ulg")
    with open(corrupt, "wb") as f:
        f.write(bytes(bad))
    r = run("info", corrupt)
    check(r.returncode == 2 and f"offset {at}" in r.stderr and "corrupt.ulg" in r.stderr,
          f"a corrupt log: exit 2 naming the file and offset {at} ({r.stderr.strip()[-160:]})")

# A ULog with raw FIFO topics at 1 kHz, written by gen/write_fifo_ulog.py
# (its format read back by pyulog and @foxglove/ulog: expected/fifo_small.*)
# from known white noise and random walks: gyrf imu on the paired FIFOs
# recovers the densities within 5 % and the random walks within 30 %, and the
# PX4 and ArduPilot files hold what the documented conversion gives.
sys.path.insert(0, os.path.join(FIX, "gen"))
import write_fifo_ulog  # noqa: E402

PX4 = {"EKF2_GYR_NOISE": (False, False, 0.0001, 0.1), "EKF2_ACC_NOISE": (True, False, 0.01, 1.0),
       "EKF2_GYR_B_NOISE": (False, True, 0.0, 0.01), "EKF2_ACC_B_NOISE": (True, True, 0.0, 0.01)}
ARDUPILOT = {"EK3_GYRO_P_NSE": (False, False, 0.0001, 0.1), "EK3_ACC_P_NSE": (True, False, 0.01, 1.0),
             "EK3_GBIAS_P_NSE": (False, True, 0.00001, 0.001), "EK3_ABIAS_P_NSE": (True, True, 0.00001, 0.02)}
with tempfile.TemporaryDirectory() as tmp:
    seconds = 600 if os.environ.get("GYRF_TEST_SCALE") == "small" else 1200
    log = os.path.join(tmp, "fifo.ulg")
    truth = write_fifo_ulog.write(log, seconds)
    out = os.path.join(tmp, "out")
    r = run("imu", log, "--topic", "sensor_imu_fifo", "--out", out, "--quiet", "--json")
    j = json.loads(r.stdout) if r.returncode == 0 else {"axes": [], "rate_hz": 0}
    check(r.returncode == 0 and abs(j["rate_hz"] - 1000.0) < 1e-6 and j["samples"] == truth["samples"],
          f"gyrf imu --topic sensor_imu_fifo: {truth['samples']} samples at 1 kHz ({r.stderr.strip()[-200:]})")
    for a in j["axes"]:
        s = "accel" if a["sensor"] == "accelerometer" else "gyro"
        n, k = a["noise_density"]["value"], a["random_walk"]["value"]
        en, ek = n / truth[s + "_N"] - 1, k / truth[s + "_K"] - 1
        check(abs(en) <= 0.05 and abs(ek) <= 0.30 and a["random_walk"]["resolved"],
              f"{a['axis']}: N {n:.4e} ({100 * en:+.1f} % of {truth[s + '_N']:g}), K {k:.4e} "
              f"({100 * ek:+.1f} % of {truth[s + '_K']:g})")

    def written(path, sep):
        values = {}
        for line in open(path):
            if line.startswith("#") or not line.strip():
                continue
            parts = line.strip().split(sep)
            name, value = (parts[2], parts[3]) if sep == "\t" else (parts[0], parts[1])
            values[name] = float(value)
        return values

    def expected(table, dt):
        out = {}
        for name, (accel, walk, lo, hi) in table.items():
            key = ("accelerometer_" if accel else "gyroscope_") + ("random_walk" if walk else "noise_density")
            out[name] = min(max(j[key]["written"] / dt ** 0.5, lo), hi)
        return out

    def agree(got, want):
        return set(got) == set(want) and all(abs(got[n] - want[n]) <= 1e-6 * want[n] for n in want)

    if j["axes"]:
        px4, want = written(os.path.join(out, "px4_ekf2.params"), "\t"), expected(PX4, 8000e-6)
        check(agree(px4, want), f"px4_ekf2.params: the four EKF2 values at the log's EKF2_PREDICT_US 8000 us: {px4}")
        ap, want = written(os.path.join(out, "ardupilot_ek3.parm"), ","), expected(ARDUPILOT, 5 / 400.0)
        check(agree(ap, want), f"ardupilot_ek3.parm: the four EK3 values at 5 frames of 400 Hz (12.5 ms): {ap}")
        text = open(os.path.join(out, "px4_ekf2.params")).read()
        check("firmware default 0.015" in text and "from the log's parameters" in text,
              "px4_ekf2.params says the firmware default beside each value and where dt came from")

print(f"1..{count}")
sys.exit(1 if failed else 0)

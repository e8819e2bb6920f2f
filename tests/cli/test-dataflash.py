#!/usr/bin/env python3
"""ArduPilot DataFlash logs through the commands: gyrf info, gyrf imu, gyrf
allan, on ArduPilot logs and a written one (tests/fixtures/dataflash) against
what pymavlink's DFReader reads from them (expected/*.dfreader.json).

Usage: test-dataflash.py GYRF SOURCE_ROOT. TAP on stdout. Needs numpy.
- gyrf info lists every IMU topic DFReader's reading holds, with its count and
  the instance's device id;
- gyrf imu on a log's GYR+ACC gives the numbers gyrf imu gives on a text file
  of DFReader's values (stamps to the microsecond);
- a log cut short reads to its last whole message and says so; a corrupt
  definition exits 2 naming the file and the offset;
- a 1 kHz log written from known white noise and random walk: gyrf imu
  recovers the densities within 5 % and the random walks within 30 %, and
  the ardupilot file converts at the log's own SCHED_LOOP_RATE.
"""
import json
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np  # noqa: F401 (the log writer)
except ImportError as e:
    print(f"1..0 # SKIP {e.name} not installed (apt-get install python3-numpy)")
    sys.exit(0)

GYRF, ROOT = sys.argv[1], sys.argv[2]
FIX = os.path.join(ROOT, "tests", "fixtures", "dataflash")
count = failed = 0


def check(ok, what):
    global count, failed
    count += 1
    failed += not ok
    print(("ok" if ok else "not ok") + f" {count} - " + " | ".join(str(what).splitlines()))


def run(*args):
    return subprocess.run([GYRF, *args], capture_output=True, text=True)


# gyrf info: the IMU topics with their counts, as DFReader reads them.
for name in ("pymavlink_test.BIN", "methodic_backend_log_80k.bin", "gyr_acc_isb.bin"):
    path = os.path.join(FIX, name)
    ref = json.load(open(os.path.join(FIX, "expected", name + ".dfreader.json")))
    r = run("info", path, "--json")
    listed = {t["name"]: t for t in json.loads(r.stdout)["topics"]} if r.returncode == 0 else {}
    want = {k: len(v["TimeUS"]) for k, v in ref["topics"].items()}
    want.update({k: len(v["t_us"]) for k, v in ref["isb"].items()})
    got = {k: t["messages"] for k, t in listed.items() if "+" not in k}
    check(r.returncode == 0 and got == want, f"gyrf info {name}: the IMU topics and counts DFReader reads ({got})")
    p = ref["parameters"]
    if "INS_GYR2_ID" in p and "IMU/1" in listed:
        check(listed["IMU/1"].get("device_id") == int(p["INS_GYR2_ID"]),
              f"gyrf info {name}: IMU/1's device id is INS_GYR2_ID {int(p['INS_GYR2_ID'])}")

cut = run("info", os.path.join(FIX, "pymavlink_test.BIN"))
check(cut.returncode == 0 and "cut at offset 65512 (AHR2, a message of 45 bytes, with 24 left)" in cut.stdout,
      "pymavlink's test log, cut at 64 KiB: read to its last whole message, said")

with tempfile.TemporaryDirectory() as tmp:
    # gyrf imu on GYR+ACC = gyrf imu on a text file of DFReader's values.
    log = os.path.join(FIX, "gyr_acc_isb.bin")
    ref = json.load(open(os.path.join(FIX, "expected", "gyr_acc_isb.bin.dfreader.json")))
    g, a = ref["topics"]["GYR"], ref["topics"]["ACC"]
    csv = os.path.join(tmp, "gyr_acc.csv")
    with open(csv, "w") as f:
        f.write("t_s,gx,gy,gz,ax,ay,az\n")
        for i, us in enumerate(g["SampleUS"]):
            f.write(f"{us // 1000000}.{us % 1000000:06d}," + ",".join(repr(v) for v in g["gyro"][i] + a["accel"][i])
                    + "\n")
    from_log = run("imu", log, "--topic", "GYR+ACC", "--format", "json", "--json", "--quiet")
    from_text = run("imu", csv, "--time-column", "t_s", "--column", "gx,gy,gz", "--units", "rad/s",
                    "--accel-column", "ax,ay,az", "--format", "json", "--json", "--quiet")
    ok = from_log.returncode == 0 and from_text.returncode == 0
    worst, pairs = 0.0, 0
    if ok:
        x_all, y_all = json.loads(from_log.stdout), json.loads(from_text.stdout)
        ok = abs(x_all["rate_hz"] - y_all["rate_hz"]) <= 1e-9 * y_all["rate_hz"] and x_all["samples"] == y_all["samples"]
        for x, y in zip(x_all["axes"], y_all["axes"]):
            for term in ("noise_density", "random_walk", "bias_instability"):
                u, v = x[term]["value"], y[term]["value"]
                worst = max(worst, abs(u - v) / abs(v) if v else (0.0 if u == v else float("inf")))
                pairs += 1
            worst = max([worst] + [abs(p - q) / q for p, q in zip(x["allan"]["dev"], y["allan"]["dev"]) if p and q])
    check(ok and pairs == 18 and worst <= 1e-12,
          f"gyrf imu on the log's GYR+ACC = gyrf imu on a text file of DFReader's values (6 axes, every term and "
          f"deviation within {worst:.2g} relative) {(from_log.stderr + from_text.stderr).strip()[-200:]}")

    # A chosen instance by its name, an older log's IMU2 by its own, a wrong one.
    r = run("allan", log, "--topic", "IMU/1", "--column", "gyro_z", "--json")
    check(r.returncode == 0 and json.loads(r.stdout).get("taus"), f"gyrf allan --topic IMU/1 ({r.stderr.strip()[-150:]})")
    r = run("allan", os.path.join(FIX, "pymavlink_test.BIN"), "--topic", "IMU2", "--column", "gyro_x", "--json")
    check(r.returncode == 0 and json.loads(r.stdout).get("taus"), f"gyrf allan --topic IMU2 on a 2017 log ({r.stderr.strip()[-150:]})")
    r = run("imu", log, "--topic", "GYR/5", "--out", tmp)
    check(r.returncode == 2 and "GYR+ACC/1" in r.stderr and "ISB_GYR" in r.stderr,
          f"--topic GYR/5: refused, the log's IMU topics listed ({r.stderr.strip()[:160]})")
    r = run("allan", log, "--topic", "ISB_GYR", "--column", "gyro_x", "--json")
    check(r.returncode == 0 and "bursts of samples" in r.stderr,
          f"the batch sampler's gyro: read, its bursts said ({r.stderr.strip()[-160:]})")

    # Corrupt: the IMU format's definition names a type that is none.
    data = bytearray(open(log, "rb").read())
    at = data.find(b"\xa3\x95\x80\xa3")  # the FMT message defining type 163 (IMU)
    data[at + 3 + 8] = ord("?")
    corrupt = os.path.join(tmp, "corrupt.bin")
    open(corrupt, "wb").write(bytes(data))
    r = run("info", corrupt)
    check(r.returncode == 2 and f"corrupt.bin: offset {at}: FMT for IMU" in r.stderr,
          f"a corrupt FMT: exit 2 naming the file and offset {at} ({r.stderr.strip()[-160:]})")

# A long log from known noise: the densities and walks recovered, the ArduPilot
# file at the log's SCHED_LOOP_RATE (300 Hz: 4 frames nearest 12 ms, 13.3 ms).
sys.path.insert(0, os.path.join(FIX, "gen"))
import write_dataflash  # noqa: E402

ARDUPILOT = {"EK3_GYRO_P_NSE": (False, False, 0.0001, 0.1), "EK3_ACC_P_NSE": (True, False, 0.01, 1.0),
             "EK3_GBIAS_P_NSE": (False, True, 0.00001, 0.001), "EK3_ABIAS_P_NSE": (True, True, 0.00001, 0.02)}
with tempfile.TemporaryDirectory() as tmp:
    seconds = 600 if os.environ.get("GYRF_TEST_SCALE") == "small" else 1200
    log = os.path.join(tmp, "long.bin")
    truth = write_dataflash.write(log, seconds=seconds, gyro_n=0.001, gyro_k=5e-4, no_extras=True, instances=1,
                                  loop_rate=300.0)
    out = os.path.join(tmp, "out")
    r = run("imu", log, "--topic", "GYR+ACC", "--out", out, "--quiet", "--json")
    j = json.loads(r.stdout) if r.returncode == 0 else {"axes": []}
    check(r.returncode == 0 and j["samples"] == truth["samples"] and abs(j["rate_hz"] / 1000.0 - 1) < 1e-3,
          f"gyrf imu --topic GYR+ACC: {truth['samples']} samples near 1 kHz ({r.stderr.strip()[-200:]})")
    for a in j["axes"]:
        n = a["noise_density"]["value"]
        if a["sensor"] == "accelerometer":
            en = n / truth["accel_N"] - 1
            check(abs(en) <= 0.05, f"{a['axis']}: N {n:.4e} ({100 * en:+.1f} % of {truth['accel_N']:g})")
            continue
        k = a["random_walk"]["value"]
        en, ek = n / truth["gyro_N"] - 1, k / truth["gyro_K"] - 1
        check(abs(en) <= 0.05 and abs(ek) <= 0.30 and a["random_walk"]["resolved"],
              f"{a['axis']}: N {n:.4e} ({100 * en:+.1f} % of {truth['gyro_N']:g}), K {k:.4e} "
              f"({100 * ek:+.1f} % of {truth['gyro_K']:g})")
    if j["axes"]:
        dt = 4 / 300.0
        got = {}
        for line in open(os.path.join(out, "ardupilot_ek3.parm")):
            if line.strip() and not line.startswith("#"):
                name, value = line.strip().split(",")
                got[name] = float(value)
        want = {}
        for name, (accel, walk, lo, hi) in ARDUPILOT.items():
            key = ("accelerometer_" if accel else "gyroscope_") + ("random_walk" if walk else "noise_density")
            want[name] = min(max(j[key]["written"] / dt ** 0.5, lo), hi)
        check(set(got) == set(want) and all(abs(got[k] - want[k]) <= 1e-6 * want[k] for k in want),
              f"ardupilot_ek3.parm: the four EK3 values at 4 frames of the log's 300 Hz (13.3 ms): {got}")
        text = open(os.path.join(out, "ardupilot_ek3.parm")).read()
        check("SCHED_LOOP_RATE 300 Hz, from the log's parameters" in text, "the file says dt came from the log")

print(f"1..{count}")
sys.exit(1 if failed else 0)

#!/usr/bin/env python3
"""Time stamps as real drivers write them, through the tool: the two driver
patterns (ROS 1 bags by ROS's own writer, tests/fixtures/bags/drivers, with
the truth they were made with), an MCAP whose summary repeats the channel but
not the schema, and the sunsided MPU6050 host-stamped recording. Each: exit 0,
the rate within 0.3 % of 1 / median step (and 0.05 % of the truth), the
missing samples and stalls of the truth, the stamp-quality warning on stderr,
the same figures in `info --json` and in `allan --json`'s "stamps".

usage: test-stamps.py GYRF SOURCE_ROOT"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tap_report import finish, report  # noqa: E402

GYRF, ROOT = sys.argv[1], sys.argv[2]
DRIVERS = os.path.join(ROOT, "tests", "fixtures", "bags", "drivers")
truth = json.load(open(os.path.join(DRIVERS, "truth.json")))


def gyrf(*args):
    return subprocess.run([GYRF, *args], capture_output=True, text=True, timeout=300)


for name, want in truth.items():
    path = os.path.join(DRIVERS, name)
    info = gyrf("info", path, "--json")
    j = json.loads(info.stdout) if info.returncode == 0 else {}
    topic = next((t for t in j.get("topics", []) if t.get("name") == want["topic"]), {})
    s = topic.get("stamps") or {}
    rate = s.get("rate_hz", 0.0)
    median_rate = 1.0 / want["median_step_s"]
    report(info.returncode == 0 and abs(rate / median_rate - 1) < 3e-3 and abs(rate / want["rate_hz"] - 1) < 5e-4
           and s.get("missing_samples") == want["missing_samples"] and s.get("stalls") == want["stalls"]
           and s.get("sequence_counter") is True,
           f"{name}: info: {rate:.4f} Hz (1 / median step {median_rate:.4f}, truth {want['rate_hz']}), "
           f"{s.get('missing_samples')} missing (truth {want['missing_samples']}), {s.get('stalls')} stalls "
           f"(truth {want['stalls']})", info.stderr[-400:] + json.dumps(topic)[:400])
    a = gyrf("allan", path, "--json")
    aj = json.loads(a.stdout) if a.returncode == 0 else {}
    warned = "gyrf: warning:" in a.stderr and "stamps at" in a.stderr and "jitter" in a.stderr
    same = bool(aj.get("stamps")) and all(s.get(k) == v for k, v in aj["stamps"].items())
    report(a.returncode == 0 and warned and same and abs(aj.get("axes", [{}])[0].get("rate_hz", 0) / rate - 1) < 1e-12,
           f"{name}: allan exits 0 at the grid's rate, one stamp-quality warning, the same \"stamps\" as info",
           a.stderr[-600:])
    if want["stalls"]:
        report(abs(s.get("longest_stall_s", 0) - want["longest_stall_s"]) < 0.01 and s.get("stall_periods") == want["stall_periods"],
               f"{name}: the longest stall {s.get('longest_stall_s')} s (truth {want['longest_stall_s']}), "
               f"{s.get('stall_periods')} stall periods (truth {want['stall_periods']})")

# The schema only in the data section (the summary repeats the channel).
noschemas = os.path.join(ROOT, "tests", "fixtures", "bags", "imu_noschemas.mcap")
info = gyrf("info", noschemas, "--json")
j = json.loads(info.stdout) if info.returncode == 0 else {}
types = [t.get("type") for t in j.get("topics", [])]
a = gyrf("allan", noschemas, "--topic", "/imu/data", "--json")
report(info.returncode == 0 and types == ["sensor_msgs/msg/Imu"] and a.returncode == 0,
       f"MCAP with the schema only in the data section: type {types}, allan --topic /imu/data exit {a.returncode}",
       info.stderr[-300:] + a.stderr[-300:])

# Host stamps of buffered bursts (the sunsided MPU6050 recording): 99.30 Hz,
# no gaps, as before the grid moved into the library.
sunsided = os.path.join(ROOT, "tests", "reference", "recordings", "mpu6050_unmoved_x_forward_10min.csv.gz")
info = gyrf("info", sunsided, "--time-column", "t_s", "--column", "gx_dps", "--json")
j = json.loads(info.stdout) if info.returncode == 0 else {}
s = j.get("stamps") or {}
report(info.returncode == 0 and abs(s.get("rate_hz", 0) - 99.30) < 0.005 and s.get("gaps") == 0 and s.get("host_bursts"),
       f"sunsided MPU6050 host stamps: {s.get('rate_hz', 0):.4f} Hz, {s.get('gaps')} gaps, host bursts {s.get('host_bursts')}",
       info.stderr[-300:] + info.stdout[:300])
finish()

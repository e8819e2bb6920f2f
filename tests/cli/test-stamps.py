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

# Real driver bags (imu_tools' sample bags; stamps.json: the figures ROS's
# own reader gives): exit 0 in info and allan, the warning line, the rate
# within 0.3 % of 1 / median step where the sensor holds one rate (the
# Razor's serial loop wanders 66-72 Hz: its rate within 0.3 % of count / span),
# nothing lost where header.seq is contiguous, the longest step as ROS reads it.
REAL = os.path.join(ROOT, "tests", "fixtures", "bags", "imu_tools")
for name, want in json.load(open(os.path.join(REAL, "stamps.json"))).items():
    path = os.path.join(REAL, name)
    info = gyrf("info", path, "--json")
    j = json.loads(info.stdout) if info.returncode == 0 else {}
    s = next((t.get("stamps") for t in j.get("topics", []) if t.get("name") == want["topic"]), None) or {}
    rate = s.get("rate_hz", 0.0)
    wandering = want["steps_over_2_median"] == 0 and name.startswith("sparkfun")
    ref = (want["messages"] - 1) / want["span_s"] if wandering else 1.0 / want["median_step_s"]
    a = gyrf("allan", path, "--json")
    warned = "gyrf: warning:" in a.stderr and "stamps at" in a.stderr
    report(info.returncode == 0 and a.returncode == 0 and warned and abs(rate / ref - 1) < 3e-3
           and s.get("missing_samples") == 0 and s.get("sequence_counter") is True
           and abs(s.get("longest_step_s", 0) - want["longest_step_s"]) < 1e-9,
           f"{name} (real driver): {rate:.4f} Hz ({'count / span' if wandering else '1 / median step'} "
           f"{ref:.4f}), {s.get('missing_samples')} missing, {s.get('stalls')} stalls, jitter "
           f"{s.get('jitter_rms_periods', 0):.3g} periods rms; info and allan exit 0 with the warning",
           info.stderr[-300:] + a.stderr[-300:])

# A vendor type's own counter (ROS 2 headers have no seq): acme CountedImu's
# packet_counter runs on over a 5-period stall and jumps by 8 where 7 samples
# were lost (tests/fixtures/bags/counted.mcap, @mcap/core).
counted = os.path.join(ROOT, "tests", "fixtures", "bags", "counted.mcap")
info = gyrf("info", counted, "--json")
j = json.loads(info.stdout) if info.returncode == 0 else {}
s = next((t.get("stamps") for t in j.get("topics", [])), None) or {}
report(info.returncode == 0 and s.get("sequence_counter") is True and s.get("gaps") == 1 and s.get("missing_samples") == 7
       and s.get("stalls") == 1 and s.get("stall_periods") == 5 and abs(s.get("rate_hz", 0) - 200) < 1e-3,
       f"vendor packet_counter: {s.get('gaps')} gap of {s.get('missing_samples')} lost (truth 7), {s.get('stalls')} stall "
       f"of {s.get('stall_periods')} periods (truth 5), {s.get('rate_hz', 0):.4f} Hz", info.stderr[-300:] + json.dumps(s))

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

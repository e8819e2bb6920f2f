#!/usr/bin/env python3
"""rosbag2's own test bags (tests/fixtures/rosbag2-suite): every bag folder
with a metadata.yaml through `gyrf info --json`, each topic's name, type and
message count as rosbag2 recorded them in topics_with_message_count; the bag
files without one open and list topics.

usage: test-rosbag2-suite.py GYRF SOURCE_ROOT"""
import json
import os
import subprocess
import sys

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tap_report import finish, report  # noqa: E402

GYRF, ROOT = sys.argv[1], sys.argv[2]
SUITE = os.path.join(ROOT, "tests", "fixtures", "rosbag2-suite")


def info(path):
    r = subprocess.run([GYRF, "info", path, "--json"], capture_output=True, text=True, timeout=120)
    return r, (json.loads(r.stdout) if r.returncode == 0 else {})


folders, loose = [], []
for here, dirs, files in sorted(os.walk(SUITE)):
    dirs.sort()
    if "metadata.yaml" in files:
        folders.append(here)
    else:
        loose += [os.path.join(here, f) for f in sorted(files) if f.endswith((".mcap", ".db3"))]

for folder in folders:
    meta = yaml.safe_load(open(os.path.join(folder, "metadata.yaml")))["rosbag2_bagfile_information"]
    want = {t["topic_metadata"]["name"]: (t["topic_metadata"]["type"], t["message_count"])
            for t in meta.get("topics_with_message_count", [])}
    r, j = info(folder)
    got = {t["name"]: (t["type"], t["messages"]) for t in j.get("topics", [])}
    report(r.returncode == 0 and got == want,
           f"{os.path.relpath(folder, SUITE)}: {len(got)} topics, {sum(c for _, c in got.values())} messages "
           f"as its metadata.yaml lists", r.stderr[-300:] + f" got {got} want {want}")
for path in loose:
    r, j = info(path)
    report(r.returncode == 0 and len(j.get("topics", [])) > 0,
           f"{os.path.relpath(path, SUITE)}: opens, {len(j.get('topics', []))} topics", r.stderr[-300:])
finish()

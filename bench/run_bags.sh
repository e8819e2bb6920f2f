#!/bin/bash
# Bag reading speed (bench/bench_bags.cpp): messages per second read through
# a "bag:" source from an uncompressed MCAP, a zstd MCAP and an uncompressed
# ROS 1 bag (1e6 sensor_msgs/Imu each, written to /tmp at setup), two PX4
# ULogs (1e6 IMU samples: sensor_combined, and the raw FIFO topics), two
# ArduPilot DataFlash logs (1e6 IMU samples: IMU, and GYR + ACC paired), and the
# in-memory CSV parse of the same samples measured in the same run, with each
# reader's ratio to it. Usage: bash bench/run_bags.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
ninja -C "$build" bench/bench-bags >/dev/null
out=$(mktemp)
"$build/bench/bench-bags" --benchmark_format=json --benchmark_out="$out" --benchmark_out_format=json >/dev/null
python=$(cat "$build/python-with-numpy.txt")
"${python:-python3}" - "$out" <<'PY'
import json, sys
res = {b["name"].split("/")[0]: b["items_per_second"] for b in json.load(open(sys.argv[1]))["benchmarks"]}
base = res["BM_csv_in_memory"]
print("%-26s %8.2f M messages/s" % ("CSV in memory (baseline)", base / 1e6))
for name, label in (("BM_mcap_uncompressed", "MCAP, uncompressed"), ("BM_mcap_zstd", "MCAP, zstd chunks"),
                    ("BM_rosbag1_uncompressed", "ROS 1 bag, uncompressed"),
                    ("BM_ulog_sensor_combined", "PX4 ULog, sensor_combined"),
                    ("BM_ulog_fifo", "PX4 ULog, FIFO (8/message)"),
                    ("BM_dataflash_imu", "DataFlash, IMU"),
                    ("BM_dataflash_gyr_acc", "DataFlash, GYR+ACC pairs")):
    print("%-26s %8.2f M messages/s   %.2f x the CSV parse" % (label, res[name] / 1e6, res[name] / base))
PY
rm -f "$out" /tmp/gyrf-bench-plain.mcap /tmp/gyrf-bench-zstd.mcap /tmp/gyrf-bench-plain.bag /tmp/gyrf-bench-combined.ulg \
    /tmp/gyrf-bench-fifo.ulg /tmp/gyrf-bench-imu.bin /tmp/gyrf-bench-gyracc.bin

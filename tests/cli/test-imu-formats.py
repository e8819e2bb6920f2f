#!/usr/bin/env python3
"""gyrf imu --format orbslam3 and basalt, read by the readers those projects use.

Usage: test-imu-formats.py GYRF ROOT. TAP on stdout. Needs Debian's
python3-opencv (cv2), python3-yaml.

ORB-SLAM3 reads its settings with OpenCV's FileStorage, each IMU value with
readParameter<float>, which refuses a node that is not isReal()
(src/Settings.cc, Settings::readIMU); it then discretises as
IMU::Calib(Tbc, Ng sf, Na sf, Ngw / sf, Naw / sf), sf = sqrt(IMU.Frequency)
(src/Tracking.cc). Basalt reads its calibration JSON with cereal (members by
name) and discretises the noise as gyro_noise_std sqrt(imu_update_rate)
(Calibration::dicrete_time_gyro_noise_std), the bias walk over dt as
gyro_bias_std sqrt(dt) (linearization/imu_block.hpp). So each file is parsed
with that reader, every value must be of the type the project wants, and the
project's own discretisation of it must give the per-sample figures of the
JSON summary (its "discrete" block) and the continuous values of Kalibr's
imu.yaml, parsed by PyYAML, as Kalibr reads it.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

try:
    import cv2
    import yaml
except ImportError as e:
    print(f"1..0 # SKIP {e.name} not installed (apt-get install python3-opencv python3-yaml)")
    sys.exit(0)

GYRF, ROOT = sys.argv[1], sys.argv[2]
BUNDLED = os.path.join(ROOT, "data", "mpu6050-imucal-7min.csv.gz")
SUNSIDED = os.path.join(ROOT, "tests", "reference", "recordings", "mpu6050_unmoved_x_forward_10min.csv.gz")
RECORDS = {
    # the bundled MPU6050 at 100 Hz given by --rate: an integer rate, which must still be a real for FileStorage
    "bundled": [BUNDLED, "--column", "gx,gy,gz", "--scale", "1/131", "--units", "deg/s", "--accel-column",
                "ax,ay,az", "--accel-scale", "9.80665/16384", "--rate", "100"],
    # host-stamped at 99.3 Hz: the rate from the stamps
    "sunsided": [SUNSIDED, "--time-column", "t_s", "--column", "gx_dps,gy_dps,gz_dps", "--units", "deg/s",
                 "--accel-column", "ax_g,ay_g,az_g", "--accel-scale", "9.80665"],
    # one gyro axis, no accelerometer
    "one-axis": [BUNDLED, "--column", "gz", "--scale", "1/131", "--units", "deg/s", "--rate", "100"],
}
count = failed = 0


def check(ok, what):
    global count, failed
    count += 1
    failed += not ok
    print(("ok" if ok else "not ok") + f" {count} - " + " | ".join(str(what).splitlines()))


def close(a, b, rel=2e-6):
    """Equal but for the 7 significant digits the files keep."""
    return a is not None and b is not None and abs(a - b) <= rel * max(abs(a), abs(b))


def written(term):
    """What a per-axis file writes of a JSON term: the value, its upper bound where unresolved."""
    return term["value"] if term["resolved"] else term["upper"]


for name, args in RECORDS.items():
    for inflate in ("1", "2"):
        tag = f"{name} --inflate {inflate}"
        x = float(inflate)
        with tempfile.TemporaryDirectory() as out:
            r = subprocess.run([GYRF, "imu", *args, "--inflate", inflate, "--out", out, "--quiet"],
                               capture_output=True, text=True)
            check(r.returncode == 0, f"{tag}: exit 0 ({r.stderr.strip()[-300:]})")
            if r.returncode != 0:
                continue
            summary = json.load(open(os.path.join(out, "imu_params.json")))
            kalibr = yaml.safe_load(open(os.path.join(out, "imu.yaml")))
            vins = yaml.safe_load(open(os.path.join(out, "vins_imu.yaml")).read().replace("%YAML:1.0", ""))
            rate = summary["rate_hz"]
            gyro = [a for a in summary["axes"] if a["sensor"] == "gyroscope"]
            accel = [a for a in summary["axes"] if a["sensor"] == "accelerometer"]

            # ORB-SLAM3 through OpenCV's FileStorage
            fs = cv2.FileStorage(os.path.join(out, "orbslam3_imu.yaml"), cv2.FILE_STORAGE_READ)
            check(fs.isOpened(), f"{tag}: orbslam3_imu.yaml opens in cv2.FileStorage")
            keys = ["IMU.NoiseGyro", "IMU.GyroWalk", "IMU.Frequency"] + (["IMU.NoiseAcc", "IMU.AccWalk"] if accel else [])
            nodes = {k: fs.getNode(k) for k in keys}
            check(all(not n.empty() and n.isReal() for n in nodes.values()),
                  f"{tag}: {', '.join(keys)} present and real, as readParameter<float> wants "
                  f"({[(k, n.type()) for k, n in nodes.items()]})")
            check(accel or fs.getNode("IMU.NoiseAcc").empty(), f"{tag}: IMU.NoiseAcc only with an accelerometer")
            v = {k: n.real() for k, n in nodes.items()}
            check(close(v["IMU.Frequency"], rate), f"{tag}: IMU.Frequency {v['IMU.Frequency']} = the rate {rate}")
            pairs = [("IMU.NoiseGyro", "gyroscope_noise_density"), ("IMU.GyroWalk", "gyroscope_random_walk")]
            if accel:
                pairs += [("IMU.NoiseAcc", "accelerometer_noise_density"), ("IMU.AccWalk", "accelerometer_random_walk")]
            check(all(close(v[o], kalibr[k]) for o, k in pairs),
                  f"{tag}: ORB-SLAM3's values are Kalibr's continuous ones ({[(v[o], kalibr[k]) for o, k in pairs]})")
            # ORB-SLAM3's discretisation Ng sqrt(f) is the per-sample sd VINS takes (gyr_n, acc_n).
            sf = math.sqrt(v["IMU.Frequency"])
            check(close(v["IMU.NoiseGyro"] * sf, vins["gyr_n"]) and (not accel or close(v["IMU.NoiseAcc"] * sf, vins["acc_n"])),
                  f"{tag}: IMU.NoiseGyro x sqrt(IMU.Frequency) = {v['IMU.NoiseGyro'] * sf:.6e}, VINS's gyr_n {vins['gyr_n']:.6e}")
            chosen = summary["gyroscope_noise_density"]
            axis = next(a for a in gyro if a["axis"] == chosen["from"])
            if axis["noise_density"]["resolved"]:
                check(close(v["IMU.NoiseGyro"] * sf, axis["discrete"]["noise_sigma"] * x),
                      f"{tag}: ... and the worst axis's per-sample sd x {inflate} ({axis['discrete']['noise_sigma']:.6e})")
            fs.release()

            # Basalt through a JSON parser, the members its calibration holds
            basalt = json.load(open(os.path.join(out, "basalt_imu.json")))
            calib = basalt.get("value0", {})
            members = ["imu_update_rate", "gyro_noise_std", "gyro_bias_std"] + (["accel_noise_std", "accel_bias_std"] if accel else [])
            check(all(m in calib for m in members), f"{tag}: basalt_imu.json value0 holds {members}")
            check(isinstance(calib.get("imu_update_rate"), float) and close(calib["imu_update_rate"], rate, 1e-15),
                  f"{tag}: imu_update_rate {calib.get('imu_update_rate')} = the rate")
            ok_vectors = all(isinstance(calib.get(m), list) and len(calib[m]) == 3 and all(isinstance(e, float) for e in calib[m])
                             for m in members[1:])
            check(ok_vectors, f"{tag}: each std is a 3-vector of reals (Eigen::Vector3d)")
            if not ok_vectors:
                continue
            for sensor, axes, prefix in (("gyroscope", gyro, "gyro"), ("accelerometer", accel, "accel")):
                if not axes:
                    continue
                if len(axes) == 3:
                    want_n = [written(a["noise_density"]) * x for a in axes]
                    want_k = [written(a["random_walk"]) * x for a in axes]
                else:
                    want_n = [summary[f"{sensor}_noise_density"]["written"]] * 3
                    want_k = [summary[f"{sensor}_random_walk"]["written"]] * 3
                got_n, got_k = calib[f"{prefix}_noise_std"], calib[f"{prefix}_bias_std"]
                check(all(close(g, w, 1e-12) for g, w in zip(got_n + got_k, want_n + want_k)),
                      f"{tag}: {prefix}_noise_std, {prefix}_bias_std per axis = N, K ({'axes' if len(axes) == 3 else 'the chosen value'})")
                # Basalt's discretisation of each against the summary's per-sample figures (resolved axes)
                if len(axes) == 3:
                    sr = math.sqrt(calib["imu_update_rate"])
                    pts = [(got_n[i] * sr, a["discrete"]["noise_sigma"] * x) for i, a in enumerate(axes)
                           if a["noise_density"]["resolved"]]
                    pts += [(got_k[i] / sr, a["discrete"]["random_walk_sigma"] * x) for i, a in enumerate(axes)
                            if a["random_walk"]["resolved"]]
                    check(pts and all(close(g, w, 1e-9) for g, w in pts),
                          f"{tag}: {prefix}: std x sqrt(rate) and bias std x sqrt(dt) = the per-sample sd and walk step "
                          f"({len(pts)} resolved values)")

print(f"1..{count}")
sys.exit(1 if failed else 0)

#!/usr/bin/env python3
"""gyrf imu: the estimator parameter files from a synthetic six-axis record.

Usage: test-imu.py GYRF FIXTURES. TAP on stdout. Needs numpy and yaml (Debian's
python3-numpy, python3-yaml).

The record is built here, independently of libgyrf, from the continuous model
Kalibr documents (its wiki page "IMU Noise Model"): per axis a white noise of
density N (continuous, unit/sqrt(Hz)), discretised as sd N / sqrt(dt), plus a
bias random walk of density K (unit/s/sqrt(Hz)), discretised as steps of sd
K sqrt(dt). Different values per axis check the axis mapping and the choice
of the worst axis. Every recovered value must lie within 3 of its stated
1-sigma of the truth, the noise densities also within 5 %.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
    import yaml
except ImportError as e:
    print(f"1..0 # SKIP {e.name} not installed (apt-get install python3-numpy python3-yaml)")
    sys.exit(0)

GYRF, FIXTURES = sys.argv[1], sys.argv[2]
RATE = 100.0
N_SAMPLES = 1_000_000  # 2.8 h
# rad/s/sqrt(Hz), rad/s^2/sqrt(Hz); m/s^2/sqrt(Hz), m/s^3/sqrt(Hz) (MEMS-like magnitudes)
GYRO_N = [1.0e-3, 1.3e-3, 0.8e-3]
GYRO_K = [4e-5, 3e-5, 6e-5]
ACC_N = [2.0e-3, 1.5e-3, 2.5e-3]
ACC_K = [1.0e-4, 2.0e-4, 1.5e-4]
KALIBR_KEYS = {"accelerometer_noise_density", "accelerometer_random_walk", "gyroscope_noise_density",
               "gyroscope_random_walk", "rostopic", "update_rate"}

count = 0
failed = 0


def check(ok, what):
    global count, failed
    count += 1
    if not ok:
        failed += 1
    what = " | ".join(str(what).splitlines())  # one TAP line
    print(("ok" if ok else "not ok") + f" {count} - {what}")


def record(seed):
    rng = np.random.default_rng(seed)
    dt = 1.0 / RATE
    cols = []
    for n, k in zip(GYRO_N + ACC_N, GYRO_K + ACC_K):
        white = n / math.sqrt(dt) * rng.standard_normal(N_SAMPLES)
        walk = np.cumsum(k * math.sqrt(dt) * rng.standard_normal(N_SAMPLES))
        cols.append(white + walk)
    t = np.arange(N_SAMPLES) * dt
    return np.column_stack([t] + cols)


def run(*args):
    return subprocess.run([GYRF, "imu", *args, "--quiet"], capture_output=True, text=True)


COLUMNS = ["--time-column", "t", "--column", "gx,gy,gz", "--units", "rad/s", "--accel-column", "ax,ay,az"]

with tempfile.TemporaryDirectory() as tmp:
    data = record(20261215)
    path = f"{tmp}/six.csv"
    np.savetxt(path, data, fmt="%.10g", delimiter=",", header="t,gx,gy,gz,ax,ay,az", comments="")
    out = f"{tmp}/full"
    os.mkdir(out)
    r = run(path, *COLUMNS, "--rate", "100", "--out", out)
    check(r.returncode == 0, f"gyrf imu runs (exit {r.returncode}: {r.stderr.strip()[:300]})")
    j = json.load(open(f"{out}/imu_params.json"))
    axes = {a["axis"]: a for a in j["axes"]}
    truth = dict(zip(["gx", "gy", "gz", "ax", "ay", "az"], zip(GYRO_N + ACC_N, GYRO_K + ACC_K)))
    for name, (n_true, k_true) in truth.items():
        a = axes[name]
        nd, rw = a["noise_density"], a["random_walk"]
        z_n = (nd["value"] - n_true) / nd["sigma"]
        check(abs(z_n) < 3 and abs(nd["value"] / n_true - 1) < 0.05,
              f"{name}: noise density {nd['value']:.5g} +- {nd['sigma']:.2g} vs {n_true:g} (z {z_n:.2f})")
        check(rw["resolved"] and abs((rw["value"] - k_true) / rw["sigma"]) < 3,
              f"{name}: random walk {rw['value']:.4g} +- {rw['sigma']} vs {k_true:g}")
        lo, hi = nd["ci68"]
        check(abs((hi - lo) / 2 - nd["sigma"]) < 1e-9 * nd["sigma"], f"{name}: 68 % interval is value +- sigma")
        cl = a["closed_loop"]
        check(cl["points"] >= 5 and cl["median_rel_error"] < 0.1,
              f"{name}: closed-loop simulation follows the data ({cl['median_rel_error']:.3f} median, {cl['points']} taus)")
    check(j["warnings"] == [], f"no warning on a clean full-rate record: {j['warnings']}")

    # Kalibr's file: its key names exactly, parsed by yaml, the worst axis.
    k = yaml.safe_load(open(f"{out}/imu.yaml"))
    check(set(k) == KALIBR_KEYS, f"imu.yaml carries exactly Kalibr's keys: {sorted(k)}")
    check(k["update_rate"] == 100, f"update_rate {k['update_rate']}")
    for key, values in (("gyroscope_noise_density", GYRO_N), ("accelerometer_noise_density", ACC_N)):
        check(abs(k[key] / max(values) - 1) < 0.05, f"{key} {k[key]:.5g}: the worst axis, within 5 % of {max(values)}")
    for key, values, sensor in (("gyroscope_random_walk", GYRO_K, "g"), ("accelerometer_random_walk", ACC_K, "a")):
        worst = max(range(3), key=lambda i: axes[sensor + "xyz"[i]]["random_walk"]["value"])
        sigma = axes[sensor + "xyz"[worst]]["random_walk"]["sigma"]
        check(abs(k[key] - values[worst]) < 3 * sigma, f"{key} {k[key]:.4g} within 3 sigma of {values[worst]}")
    wm = j["worst_and_mean"]["gyroscope"]["noise_density"]
    true_mean_n = sum(GYRO_N) / 3
    check(wm["worst"]["from"] == "gy" and abs(wm["worst"]["value"] / max(GYRO_N) - 1) < 0.05
          and abs(wm["mean"]["value"] / true_mean_n - 1) < 0.05,
          f"the worst axis (gy, truly {max(GYRO_N)}) and the mean ({wm['mean']['value']:.5g}, truly {true_mean_n:.5g}) "
          "are both reported, each within 5 % of the truth")
    check(j["choice"] == "worst" and j["gyroscope_noise_density"]["from"] == "gy",
          f"the choice is recorded: {j['choice']} from {j['gyroscope_noise_density']['from']}")

    # OpenVINS: OpenCV's %YAML:1.0 line, then Kalibr's keys under imu0.
    text = open(f"{out}/kalibr_imu_chain.yaml").read()
    check(text.startswith("%YAML:1.0\n"), "kalibr_imu_chain.yaml starts with %YAML:1.0")
    ov = yaml.safe_load(text.split("\n", 1)[1])["imu0"]
    check(ov["gyroscope_noise_density"] == k["gyroscope_noise_density"] and ov["model"] == "kalibr"
          and len(ov["T_i_b"]) == 4, "OpenVINS imu0 block")
    # VINS: per-sample values, density x sqrt(rate), random walk x sqrt(rate).
    v = yaml.safe_load(open(f"{out}/vins_imu.yaml").read().split("\n", 1)[1])
    # Checked against the generated truth: the worst axis's density x sqrt(100 Hz)
    # within 5 %, its random walk x sqrt(100 Hz) within 3 of its stated sigmas.
    sqrt_rate = math.sqrt(RATE)
    k_sigma = {s: max((axes[s + c]["random_walk"] for c in "xyz"), key=lambda rw: rw["value"])["sigma"] for s in "ga"}
    check(abs(v["gyr_n"] / (max(GYRO_N) * sqrt_rate) - 1) < 0.05 and abs(v["acc_n"] / (max(ACC_N) * sqrt_rate) - 1) < 0.05
          and abs(v["gyr_w"] - max(GYRO_K) * sqrt_rate) < 3 * k_sigma["g"] * sqrt_rate
          and abs(v["acc_w"] - max(ACC_K) * sqrt_rate) < 3 * k_sigma["a"] * sqrt_rate,
          f"VINS discrete values {v} vs the truth x sqrt(rate): gyr_n {max(GYRO_N) * sqrt_rate:g}, "
          f"acc_n {max(ACC_N) * sqrt_rate:g}, gyr_w {max(GYRO_K) * sqrt_rate:g}, acc_w {max(ACC_K) * sqrt_rate:g}")
    m = open(f"{out}/imu_params.m").read()
    check("gyroparams('NoiseDensity', [" in m and "accelparams(" in m and "'SampleRate', 100" in m,
          "MATLAB imuSensor script")

    # --inflate: written values scaled, and said so.
    out2 = f"{tmp}/inflated"
    os.mkdir(out2)
    r = run(path, *COLUMNS, "--out", out2, "--format", "kalibr", "--inflate", "3", "--choose", "mean")
    k2 = yaml.safe_load(open(f"{out2}/imu.yaml"))
    check(r.returncode == 0 and abs(k2["gyroscope_noise_density"] / (3 * true_mean_n) - 1) < 0.05
          and "INFLATED" in open(f"{out2}/imu.yaml").read() and not os.path.exists(f"{out2}/vins_imu.yaml"),
          "--inflate 3 --choose mean --format kalibr: mean x 3, recorded, one file")

    # Decimated by 4 without filtering: the stamps show 25 Hz, the sensor ran
    # at 100 Hz; the white noise keeps its per-sample sd, so the density read
    # is sqrt(4) = 2x the truth, and the output says so.
    dec = f"{tmp}/dec.csv"
    np.savetxt(dec, data[::4], fmt="%.10g", delimiter=",", header="t,gx,gy,gz,ax,ay,az", comments="")
    out3 = f"{tmp}/dec"
    os.mkdir(out3)
    r = run(dec, *COLUMNS, "--rate", "100", "--out", out3, "--format", "json")
    jd = json.load(open(f"{out3}/imu_params.json"))
    check(r.returncode == 0 and any("decimated" in w for w in jd["warnings"]) and "gyrf: warning:" in r.stderr
          and "decimated" in r.stderr, f"decimated record: warned ({jd['warnings'][:1]})")
    ratio = jd["axes"][0]["noise_density"]["value"] / GYRO_N[0]
    check(1.9 < ratio < 2.1 and abs(jd["rate_hz"] - 25) < 1e-6, f"decimated: density {ratio:.3f}x the truth at 25 Hz (sqrt 4 = 2)")

    # The closed loop on a record with all five terms (the noise-term tests'
    # generator: flicker by Kasdin's fractional integration in numpy, not the
    # pole sum the closed loop simulates with): the simulated curve must follow
    # the measured one, flicker floor included.
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from noise_generator import gyro as five_term_gyro  # noqa: E402
    five = f"{tmp}/five.csv"
    np.savetxt(five, five_term_gyro(20261216), fmt="%.10g", header="Fs,100\ngz", comments="")
    r = run(five, "--column", "gz", "--units", "deg/s", "--out", out, "--format", "json", "--json")
    cl = json.loads(r.stdout)["axes"][0]["closed_loop"] if r.returncode == 0 else {}
    check(r.returncode == 0 and cl["median_rel_error"] < 0.05 and cl["worst_ratio"] < 1.3,
          f"closed loop on a five-term gyro with flicker: {cl}")

    # Gaps in the stamps: warned, in the files too.
    gap = f"{tmp}/gap.csv"
    np.savetxt(gap, np.delete(data[:200000], np.s_[50000:50300], axis=0), fmt="%.10g", delimiter=",",
               header="t,gx,gy,gz,ax,ay,az", comments="")
    out5 = f"{tmp}/gap"
    os.mkdir(out5)
    r = run(gap, *COLUMNS, "--out", out5, "--format", "kalibr")
    check(r.returncode == 0 and "gap" in r.stderr and "300 sample(s) missing" in open(f"{out5}/imu.yaml").read(),
          "a gap of 300 samples: warned and written into the file")

    # The plot: the measured curves, the fitted model and the closed-loop simulation.
    if subprocess.run([GYRF, "--version"], capture_output=True, text=True).returncode == 0:
        r = run(gap, *COLUMNS, "--out", out5, "--format", "json", "--plot", f"{out5}/allan.svg")
        if r.returncode == 0:
            jg = json.load(open(f"{out5}/imu_params.json"))
            sim = [v for v in jg["axes"][0]["allan"]["simulated_dev"] if v is not None]
            check(os.path.getsize(f"{out5}/allan.svg") > 10000 and len(sim) >= 10,
                  f"--plot written; the simulated curve it overlays is in the JSON ({len(sim)} taus)")
        else:
            check("PLplot" in r.stderr or "plot" in r.stderr, f"--plot without PLplot: said so ({r.stderr.strip()[:100]})")

    # A bag: the topic goes into rostopic; six axes found.
    out4 = f"{tmp}/bag"
    os.mkdir(out4)
    r = run(os.path.join(FIXTURES, "bags", "imu_plain.mcap"), "--out", out4, "--format", "kalibr")
    kb = yaml.safe_load(open(f"{out4}/imu.yaml")) if r.returncode == 0 else {}
    check(r.returncode == 0 and set(kb) == KALIBR_KEYS and kb["rostopic"].startswith("/"),
          f"MCAP bag: Kalibr file with the bag's topic {kb.get('rostopic')} ({r.stderr.strip()[:200]})")

    # gyrf filter --model-from allan: every estimator runs on the random walk +
    # Gauss-Markov model of the Allan terms; the KF equals an exact Kalman
    # filter of that model written here (state [bias_rw, gm], H = [1, 1]).
    short = f"{tmp}/short.csv"
    np.savetxt(short, data[:20000, :2], fmt="%.10g", delimiter=",", header="t,gx", comments="")
    results = {}
    for method in ("kf", "ukf", "pf", "rpf", "opf"):
        r = subprocess.run([GYRF, "filter", short, "--time-column", "t", "--column", "gx", "--units", "rad/s",
                            "--model-from", "allan", "--method", method, "--json", "--quiet"],
                           capture_output=True, text=True)
        ok = r.returncode == 0
        results[method] = json.loads(r.stdout)["axes"][0] if ok else None
        check(ok and results[method]["model"]["from"] == "allan", f"filter --model-from allan --method {method} runs")
    kf = results["kf"]
    if kf:
        mdl = kf["model"]
        y = np.array(kf["measurement"]) - kf["mean_removed"]
        phi = math.exp(-1 / (RATE * mdl["gm_tau_s"])) if mdl["gm_tau_s"] > 0 else 0.0
        s2 = mdl["gm_sigma"] ** 2
        q_gm = s2 * (1 - phi * phi)
        x = np.zeros(2)
        P = np.diag([mdl["var_v"] + s2, s2])  # the documented default prior: bias sd^2 = var_v + s^2
        F = np.diag([1.0, phi])
        Q = np.diag([mdl["rw_var"], q_gm])
        H = np.array([1.0, 1.0])
        z = np.empty(len(y))
        for i, yk in enumerate(y):
            x = F @ x
            P = F @ P @ F.T + Q
            S = H @ P @ H + mdl["var_v"]
            K = P @ H / S
            x = x + K * (yk - H @ x)
            P = P - np.outer(K, H @ P)
            z[i] = H @ x
        est = np.array(kf["estimate"]) - kf["mean_removed"]
        err = np.max(np.abs(est - z)) / np.std(y)
        check(err < 1e-9, f"filter --model-from allan --method kf equals an exact 2-state KF ({err:.2g} of the sd)")
        check(abs(mdl["var_v"] / (axes["gx"]["noise_density"]["value"] ** 2 * RATE) - 1) < 0.05,
              f"the model's white noise is N^2 rate: {mdl['var_v']:.4g}")
        for method in ("ukf", "pf", "rpf", "opf"):
            if results[method]:
                d = np.array(results[method]["estimate"]) - np.array(kf["estimate"])
                sd = np.median(kf["std"])
                check(np.sqrt(np.mean(d[1000:] ** 2)) < 0.5 * sd,
                      f"{method} follows the KF on the Allan model (rms {np.sqrt(np.mean(d[1000:] ** 2)) / sd:.3f} posterior sd)")
    r = subprocess.run([GYRF, "filter", short, "--column", "gx", "--rate", "100", "--model-from", "allan", "--ar", "0.5",
                        "--q", "1", "--r", "1"], capture_output=True, text=True)
    check(r.returncode == 2 and "exclude" in r.stderr, "--model-from allan with --ar refused")

    # A gyro-only topic (geometry_msgs/Vector3Stamped): the gyro fields alone, said so.
    r = run(os.path.join(FIXTURES, "bags", "ros1_custom.bag"), "--topic", "/gyro", "--out", out4, "--format", "kalibr")
    text = open(f"{out4}/imu.yaml").read() if r.returncode == 0 else ""
    kg = yaml.safe_load(text) if text else {}
    check(set(kg) == {"gyroscope_noise_density", "gyroscope_random_walk", "rostopic", "update_rate"}
          and kg["rostopic"] == "/gyro" and "no accelerometer" in text, f"gyro-only bag topic: {sorted(kg)}")

    # Bad input: a clear message, exit 2, nothing written.
    r = run(path, "--time-column", "t", "--column", "gx", "--out", out)
    check(r.returncode == 2 and "--units" in r.stderr, f"no unit: refused ({r.stderr.strip()})")
    # A folder that does not exist yet is made (parents too); a file in the way is refused.
    r = run(path, *COLUMNS, "--out", f"{tmp}/missing/deeper", "--format", "kalibr")
    check(r.returncode == 0 and os.path.isfile(f"{tmp}/missing/deeper/imu.yaml"),
          f"--out a new folder: made and written ({r.stderr.strip()})")
    open(f"{tmp}/a_file", "w").close()
    r = run(path, *COLUMNS, "--out", f"{tmp}/a_file")
    check(r.returncode == 2 and "not a directory" in r.stderr, f"--out a file: refused ({r.stderr.strip()})")
    r = run(path, *COLUMNS, "--inflate", "0.5", "--out", out)
    check(r.returncode == 2 and "--inflate" in r.stderr, "--inflate < 1 refused")

print(f"1..{count}")
sys.exit(1 if failed else 0)

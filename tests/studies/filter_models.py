#!/usr/bin/env python3
"""AR model vs the model from the Allan terms, on held-out stretches of real gyros.

Usage: filter_models.py GYRF SOURCE_ROOT [EXTRA_DATA]   (Debian's python3 with numpy)

Per recording and axis: both models are built by `gyrf filter --json` from the
first 70 % of the record (`--model-from ar`: AR(p) + white noise by exact ML,
order by BIC up to 4; `--model-from allan`: random walk from K + Gauss-Markov
from the Allan floor + white noise from N, gyrf_model_from_noise). Each is then
run as an exact Kalman filter, written here in numpy (independent of the
library's filters), over the held-out last 30 % (the training mean removed),
and scored by its one-step predictions of the gyro output: the RMSE of the
innovations, the mean negative log-likelihood per sample, and the mean
normalised squared innovation (1 for a model whose predicted variance is
honest). Prints a markdown table for docs/imu-params.md.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

gyrf, root = sys.argv[1], sys.argv[2]
extra = sys.argv[3] if len(sys.argv) > 3 else None


def load(path, column, scale, skip):
    import gzip
    with gzip.open(path, "rt") as f:
        lines = f.read().splitlines()[skip:]
    header = lines[0].split(",")
    i = header.index(column)
    return np.array([float(l.split(",")[i]) for l in lines[1:]]) * scale


runs = [("MPU6050 imucal (bundled)", os.path.join(root, "data", "mpu6050-imucal-7min.csv.gz"), c, 1 / 131, 4)
        for c in ("gx", "gy", "gz")]
if extra:
    for run in range(1, 7):
        path = os.path.join(extra, "adis16405-calgary", f"adis16405_rep{run}_gyro_counts.csv.gz")
        runs += [(f"ADIS16405 run {run}", path, c, 0.05, 0) for c in ("gx_count", "gy_count", "gz_count")]


def model(train_path, which):
    r = subprocess.run([gyrf, "filter", train_path, "--rate", "100", "--column", "y", "--method", "kf",
                        "--model-from", which, "--json", "--quiet"], capture_output=True, text=True, check=True)
    return json.loads(r.stdout)["axes"][0]["model"]


def kalman_scores(F, Q, H, R, P0, y):
    """One-step innovations of an exact KF: rmse, mean NLL, mean e^2/f."""
    n = F.shape[0]
    x = np.zeros(n)
    P = P0.copy()
    e2 = nll = nis = 0.0
    for yk in y:
        x = F @ x
        P = F @ P @ F.T + Q
        f = H @ P @ H + R
        e = yk - H @ x
        K = P @ H / f
        x = x + K * e
        P = P - np.outer(K, H @ P)
        e2 += e * e
        nll += 0.5 * (math.log(2 * math.pi * f) + e * e / f)
        nis += e * e / f
    m = len(y)
    return math.sqrt(e2 / m), nll / m, nis / m


def ar_system(m):
    a = np.array(m["ar"])
    p = len(a)
    F = np.zeros((p, p))
    F[0, :] = a
    F[1:, :-1] = np.eye(p - 1)
    Q = np.zeros((p, p))
    Q[0, 0] = m["q"]
    # stationary covariance: solve P = F P F' + Q
    P0 = np.linalg.solve(np.eye(p * p) - np.kron(F, F), Q.reshape(-1)).reshape(p, p)
    H = np.zeros(p)
    H[0] = 1
    return F, Q, H, m["r"], P0


def allan_system(m):
    phi = math.exp(-1 / (100.0 * m["gm_tau_s"])) if m["gm_tau_s"] > 0 else 0.0
    s2 = m["gm_sigma"] ** 2
    F = np.diag([1.0, phi])
    Q = np.diag([m["rw_var"], s2 * (1 - phi * phi)])
    P0 = np.diag([m["var_v"] + s2, s2])
    return F, Q, np.array([1.0, 1.0]), m["var_v"], P0


print("| recording | axis | AR model | innovation RMSE AR / Allan (deg/s) | NLL per sample AR / Allan | e^2/f AR / Allan |")
print("| --- | --- | --- | --- | --- | --- |")
with tempfile.TemporaryDirectory() as tmp:
    for name, path, column, scale, skip in runs:
        y = load(path, column, scale, skip)
        cut = int(0.7 * len(y))
        train, test = y[:cut], y[cut:] - y[:cut].mean()
        tp = os.path.join(tmp, "train.csv")
        np.savetxt(tp, train, fmt="%.10g", header="y", comments="")
        ar = model(tp, "ar")
        al = model(tp, "allan")
        s_ar = kalman_scores(*ar_system(ar), test)
        s_al = kalman_scores(*allan_system(al), test)
        print(f"| {name} | {column} | AR({len(ar['ar'])}) | {s_ar[0]:.5f} / {s_al[0]:.5f} | {s_ar[1]:.4f} / {s_al[1]:.4f} | "
              f"{s_ar[2]:.3f} / {s_al[2]:.3f} |", flush=True)

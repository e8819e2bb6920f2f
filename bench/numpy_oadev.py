#!/usr/bin/env python3
"""Baseline for bench/run.sh: octave-tau overlapping ADEV with confidence
intervals written the way allantools does it (vectorised numpy per tau, noise
identification by the lag-1 autocorrelation on the decimated phase with a
numpy polyfit detrend, Greenhall EDF, scipy chi-squared quantiles). Written
here for the comparison, not taken from allantools.

usage: numpy_oadev.py N [repeats]   prints the best wall time in seconds.
"""
import sys
import time

import numpy as np
from scipy.stats import chi2


def lag1_acf(v):
    v = v - v.mean()
    return np.dot(v[:-1], v[1:]) / np.dot(v, v)


def noise_id(phase, m, dmax=2):
    v = phase[::m]
    t = np.arange(len(v), dtype=float)
    v = v - np.polyval(np.polyfit(t, v, 2), t)
    d = 0
    while True:
        r1 = lag1_acf(v)
        rho = r1 / (1.0 + r1)
        if rho < 0.25 or d >= dmax:
            return int(-np.round(2 * rho) - 2 * d) + 2
        v = np.diff(v)
        d += 1


def sw(t, a):
    t = abs(t)
    return {2: -t, 1: (t * t * np.log(t)) if t else 0.0, 0: t ** 3,
            -1: (t ** 4 * np.log(t)) if t else 0.0, -2: t ** 5,
            -3: (t ** 6 * np.log(t)) if t else 0.0, -4: t ** 7}[a]


def sx(t, F, a):
    if np.isinf(F):
        return sw(t, a + 2)
    return F * F * (2 * sw(t, a) - sw(t - 1 / F, a) - sw(t + 1 / F, a))


def sz(t, F, a):
    return 6 * sx(t, F, a) - 4 * (sx(t - 1, F, a) + sx(t + 1, F, a)) + sx(t - 2, F, a) + sx(t + 2, F, a)


def edf_oadev(alpha, m, N):
    """Greenhall & Riley (2004) for the overlapping Allan variance (d = 2),
    exact-sum branch plus the large-r table for alpha <= 0 (Table 2)."""
    d, S, F = 2, m, m
    L = m / F + m * d
    M = 1 + np.floor(S * (N - L) / m)
    J = min(M, (d + 1) * S)
    r = M / S
    if J <= 100:
        Fp = m if (alpha > 0 or m * (d + 1) <= 100) else np.inf
        s = sz(0, Fp, alpha) ** 2 + (1 - J / M) * sz(J / S, Fp, alpha) ** 2
        s += sum(2 * (1 - j / M) * sz(j / S, Fp, alpha) ** 2 for j in range(1, int(J)))
        return sz(0, Fp, alpha) ** 2 * M / s
    table = {0: (2 / 3, 1 / 3), -1: (0.852, 0.375), -2: (1.079, 0.368), 2: (35 / 18, 1.0), 1: (790.0, 410.0)}
    a0, a1 = table[alpha]
    return 1.0 / ((1.0 / r) * (a0 - a1 / r))


def oadev_with_ci(y, rate):
    tau0 = 1.0 / rate
    phase = np.concatenate(([0.0], np.cumsum(y - y.mean()) * tau0))
    N = len(phase)
    out = []
    m = 1
    while 2 * m < N:
        d2 = phase[2 * m:] - 2 * phase[m:-m] + phase[:-2 * m]
        dev = np.sqrt(np.mean(d2 * d2) / 2) / (m * tau0)
        alpha = noise_id(phase, m) if N // m >= 30 else 0
        edf = edf_oadev(max(-2, min(2, alpha)), m, N)
        lo = dev * np.sqrt(edf / chi2.ppf(0.8415, edf))
        hi = dev * np.sqrt(edf / chi2.ppf(0.1585, edf))
        out.append((m * tau0, dev, lo, hi))
        m *= 2
    return out


def main():
    n = int(sys.argv[1])
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    rng = np.random.default_rng(42)
    y = 0.3 + 0.05 * rng.standard_normal(n) + np.cumsum(1e-4 * rng.standard_normal(n))
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        oadev_with_ci(y, 100.0)
        best = min(best, time.perf_counter() - t0)
    print("%.6f" % best)


if __name__ == "__main__":
    main()

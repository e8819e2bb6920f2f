#!/usr/bin/env python3
"""Exact ML of AR(2) + white measurement noise, libgyrf against statsmodels in
the same run: gyrf.identify(method="ml", order=2) and statsmodels' SARIMAX
(order=(2, 0, 0), measurement_error=True, the same exact Gaussian likelihood
through its own Kalman filter) on the same 2e5 samples; then libgyrf alone on
1e6 samples and order selection 1..10 by BIC. Prints times, the speed-up and
both log-likelihoods (libgyrf's must not be lower). statsmodels is told the
mean is zero (trend="n") and gyrf detrends by the sample mean, which on this
zero-mean record changes the likelihood by far less than the tolerance.

Usage: PYTHONPATH=build/bindings/python LD_LIBRARY_PATH=build/src bench/bench_ml.py [--no-selection]
"""
import resource
import sys
import time
import warnings

import numpy as np
from scipy.signal import lfilter

import gyrf


def record(n, seed=1):
    rng = np.random.default_rng(seed)
    z = lfilter([1.0], [1.0, -1.2, 0.3], 0.01 * rng.standard_normal(n))
    return z + 0.02 * rng.standard_normal(n)


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


y = record(1_000_000)
small = y[:200_000] - y[:200_000].mean()
t_ours, m = timed(lambda: gyrf.identify(small, 100.0, method="ml", order=2, outliers="off"))
from statsmodels.tsa.statespace.sarimax import SARIMAX  # noqa: E402 (import cost not timed)
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    t_sm, res = timed(lambda: SARIMAX(small, order=(2, 0, 0), trend="n", measurement_error=True).fit(disp=False))
print(f"2e5 samples: libgyrf {t_ours:.3f} s, statsmodels SARIMAX {t_sm:.3f} s: {t_sm / t_ours:.1f}x; "
      f"lnL libgyrf {m.loglik:.6f}, statsmodels {res.llf:.6f} (difference {m.loglik - res.llf:+.2e})")
t_big, mb = timed(lambda: gyrf.identify(y, 100.0, method="ml", order=2, outliers="off"))
print(f"1e6 samples, AR(2) + noise: {t_big:.3f} s, a = {mb.coef[0]:.6f}, {mb.coef[1]:.6f}, lnL {mb.loglik:.4f}")
if "--no-selection" not in sys.argv:
    t_sel, ms = timed(lambda: gyrf.identify(y, 100.0, method="ml", max_order=10, outliers="off"))
    print(f"1e6 samples, orders 1..10 by BIC: {t_sel:.1f} s, order {ms.order}")
print(f"peak resident memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")

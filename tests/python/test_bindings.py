#!/usr/bin/env python3
"""The Python bindings against the C API: same numbers, right exceptions, no leaks.

Usage: test_bindings.py C_REFERENCE (the helper that runs the C API on a file).
Run by meson test with the build tree's bindings on PYTHONPATH. TAP output.
"""
import os
import subprocess
import sys
import tempfile
import threading

import numpy as np

import gyrf
from gyrf import capi

C_REFERENCE = sys.argv[1]
results = []


def check(desc, cond, detail=""):
    results.append(bool(cond))
    print(f"{'ok' if cond else 'not ok'} {len(results)} - {desc}")
    if not cond and detail:
        print(f"# {detail}")


def raises(desc, exc, fn, text=None):
    try:
        fn()
    except exc as e:
        check(desc, text is None or text in str(e), f"message: {e}")
        return
    except Exception as e:  # wrong class
        check(desc, False, f"raised {type(e).__name__}: {e}")
        return
    check(desc, False, "nothing raised")


def c_api(*args, n_out):
    with tempfile.TemporaryDirectory() as tmp:
        src, dst = os.path.join(tmp, "in"), os.path.join(tmp, "out")
        args[0].astype(np.float64).tofile(src)
        subprocess.run([C_REFERENCE, args[1], src, dst] + [str(a) for a in args[2:]], check=True)
        return np.fromfile(dst, dtype=np.float64)


rng = np.random.default_rng(20261213)
# AR(2) drift of the paper plus white noise, 10 Hz.
n = 20000
z = np.zeros(n)
w = rng.standard_normal(n)
for k in range(2, n):
    z[k] = 0.5235 * z[k - 1] - 0.2411 * z[k - 2] + w[k]
y = z + np.sqrt(0.5) * rng.standard_normal(n)

# 1. Allan: the same doubles as the C API (tau, dev, CI bounds).
r = gyrf.allan(y, rate=10.0)
raw = c_api(y, "allan", 10.0, n_out=None)
ref, tail = raw[:-8].reshape(5, -1), raw[-8:]
ours = np.vstack([r.tau, r.dev, r.ci_low, r.ci_high, r.model_dev])
rel = np.max(np.abs(ours - ref) / np.abs(ref))
check(f"allan equals the C API ({ref.shape[1]} taus, model curve too, max rel diff {rel:.1e} <= 1e-15)", rel <= 1e-15)
mine = np.array([r.noise["N"][0], r.noise["B"][0], r.noise["K"][0], r.noise_bounds["N"][1], r.noise_bounds["B"][1],
                 r.noise_bounds["K"][1], r.bias_instability["value"], r.fit["worst_ratio"]])
check("allan noise terms, bounds, bias instability and fit figures equal the C API",
      np.array_equal(np.isnan(mine), np.isnan(tail)) and np.allclose(mine[~np.isnan(mine)], tail[~np.isnan(tail)], rtol=0, atol=0))
check("allan result fields", set(r.fit) == {"chi2_per_dof", "dof", "model_error", "median_rel_error", "worst_ratio",
                                            "tau_min", "tau_max"} and set(r.bias_instability) == {"value", "tau", "ci_low",
                                            "ci_high", "resolved"} and all(isinstance(b[0], bool) for b in r.noise_bounds.values()))

# 2. Filters: bit-identical drift for the same seed, every method.
for method in ("kf", "ukf", "pf", "rpf", "opf"):
    f = gyrf.Filter(coef=[0.5235, -0.2411], noise_var=1.0, measurement_var=0.5, rate=10.0,
                    method=method, particles=100, seed=7)
    ours = f.run(y)
    ref = c_api(y, "filter", method, 100, 7, 0.5235, -0.2411, 1.0, 0.5, 10.0, n_out=None)
    check(f"{method}: drift bit-identical to the C API ({n} samples)", np.array_equal(ours, ref))

# push() sample by sample gives what run() gives.
f1 = gyrf.Filter(coef=[0.5235, -0.2411], noise_var=1.0, measurement_var=0.5, rate=10.0, method="rpf", seed=3)
f2 = gyrf.Filter(coef=[0.5235, -0.2411], noise_var=1.0, measurement_var=0.5, rate=10.0, method="rpf", seed=3)
block = f1.run(y[:500])
last = None
for k in range(500):
    f2.push(k / 10.0, y[k])
check("push() one by one equals run() on the block", f2.estimate.drift == block[-1] and f2.estimate.samples == 500)
# A gap of 1e9 periods: one restart from the prior (the paper's AR(2) forgets in 32 steps),
# one of 10 periods: 10 prediction steps; counted, not timed.
fg = gyrf.Filter(coef=[0.5235, -0.2411], noise_var=1.0, measurement_var=0.5, rate=10.0, method="kf")
fg.push(0.0, 0.1)
fg.push(1.1, 0.1)
fg.push(1.1 + 1e8, 0.1)
st = fg.estimate
check("push() over gaps: predicted_steps 10, prior_resets 1, gap_steps 10 + 999999999",
      st.predicted_steps == 10 and st.prior_resets == 1 and st.gap_steps == 10 + 999999999, str(st))

# 3. identify: a model with the library's numbers, attributes as documented.
m = gyrf.identify(y, rate=10.0, method="yw", order=2)
ar = capi.gyrf_ar()
ar.set_param(capi.GYRF_AR_PARAM_ORDER, 2)
ar.identify(y, 10.0)
check("identify(order=2) coef equals the low-level call", np.array_equal(m.coef, ar.get_array(capi.GYRF_AR_COEF))
      and m.order == 2)
mf = gyrf.Filter(m, method="kf")
check("Filter(model) adds the removed mean back", abs(np.mean(mf.run(y + 5.0)) - 5.0) < 0.5)

# 3b. Names come from the library's tables: every statistic and method it has, nothing else.
check("statistics enumerated from the C API",
      sorted(gyrf._STATS) == sorted(["oadev", "adev", "mdev", "hdev", "ohdev", "tdev", "totdev", "mtotdev"]))
check("methods enumerated from the C API", list(gyrf._FILTERS) == ["kf", "ukf", "pf", "rpf", "opf"])
# MTOTDEV of the NBS14 10-point phase set (SP 1065 test data; the Stable32
# values of tests/reference/allan: 64.509 at m = 1, 64.794 at m = 2).
nbs14 = np.array([0.0, 103.11111, 123.22222, 157.33333, 166.44444, 48.55555, -96.33333, -2.22222, 111.88889, 0.0])
mt = gyrf.allan(nbs14, 1.0, stat="mtotdev", input="angle", taus=[1.0, 2.0]).dev
check(f"mtotdev of NBS14-10 {mt[0]:.5f}, {mt[1]:.5f} (Stable32 64.509, 64.794)",
      abs(mt[0] / 64.509 - 1) < 1e-4 and abs(mt[1] / 64.794 - 1) < 1e-4)

# 4. Arrays: other dtypes converted, non-contiguous views work, results owned by Python.
yi = np.round(y * 100).astype(np.int32)
check("int32 input is converted", np.array_equal(gyrf.allan(yi, 10.0).dev, gyrf.allan(yi.astype(float), 10.0).dev))
strided = y[::2]
check("non-contiguous input works", np.array_equal(gyrf.allan(strided, 10.0).dev,
                                                   gyrf.allan(np.ascontiguousarray(strided), 10.0).dev))
dev = gyrf.allan(y, 10.0).dev
check("returned arrays own their data", dev.flags.owndata and dev.flags.writeable)
h = capi.gyrf_allan()
h.compute(y, 10.0)
arr = h.get_array(capi.GYRF_ALLAN_DEV)
del h
check("an array outlives its handle", np.array_equal(arr, dev))

# 5. Exceptions by status.
raises("empty array -> ValueError", ValueError, lambda: gyrf.allan(np.array([]), 10.0))
raises("empty array at the low level -> ValueError", ValueError, lambda: capi.gyrf_allan().compute(np.array([]), 10.0))
raises("NaN -> gyrf.DataError naming the index", gyrf.DataError, lambda: gyrf.allan(np.r_[y[:10], np.nan], 10.0),
       "sample 10")
raises("gyrf.DataError is a ValueError", ValueError, lambda: gyrf.identify([1.0, np.inf, 2.0] * 10, 10.0))
raises("rate <= 0 -> ValueError with the argument named", ValueError, lambda: gyrf.allan(y, 0.0), "rate_hz")
raises("unknown statistic -> ValueError", ValueError, lambda: gyrf.allan(y, 10.0, stat="xdev"))
raises("strings -> ValueError (not convertible)", ValueError, lambda: gyrf.allan(["a", "b", "c"], 10.0))
raises("2-D input to allan -> ValueError", ValueError, lambda: gyrf.allan(np.ones((10, 2)), 10.0))
raises("non-stationary model -> ValueError", ValueError,
       lambda: gyrf.Filter(coef=[1.2], noise_var=1.0, measurement_var=0.1, rate=10.0, method="kf"))
raises("wrong number of values per axis -> ValueError", ValueError,
       lambda: gyrf.Filter(coef=[0.5], noise_var=1.0, measurement_var=0.1, rate=10.0, method="kf").push(0.0, [1, 2]))
raises("1e15 particles -> MemoryError", MemoryError,
       lambda: gyrf.Filter(coef=[0.5], noise_var=1.0, measurement_var=0.1, rate=10.0, method="pf", particles=1e15))
raises("estimate before any sample -> gyrf.Error (wrong state)", gyrf.Error,
       lambda: gyrf.Filter(coef=[0.5], noise_var=1.0, measurement_var=0.1, rate=10.0, method="kf").estimate)
raises("gyrf.Error is a RuntimeError", RuntimeError,
       lambda: gyrf.Filter(coef=[0.5], noise_var=1.0, measurement_var=0.1, rate=10.0, method="kf").estimate)
raises("time going backwards -> gyrf.DataError", gyrf.DataError,
       lambda: [f2.push(0.0, 1.0)])
try:
    gyrf.allan(y, 0.0)
except ValueError as e:
    check("exception carries .status", getattr(e, "status", None) == capi.GYRF_E_INVALID_ARG)

# 6. No leaks: 10 000 create/filter/destroy cycles keep the resident size flat.


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


small = y[:200]


def cycles(k):
    for _ in range(k):
        f = gyrf.Filter(coef=[0.5235, -0.2411], noise_var=1.0, measurement_var=0.5, rate=10.0,
                        method="rpf", particles=50, seed=1)
        f.run(small)
        f.estimate
        a = capi.gyrf_allan()
        a.compute(small, 10.0)
        a.get_array(capi.GYRF_ALLAN_DEV)
        try:
            gyrf.allan(small[:2], 10.0)
        except ValueError:
            pass


cycles(1000)
before = rss_kib()
cycles(10000)
grown = rss_kib() - before
check(f"10 000 create/filter/destroy cycles: resident size grew {grown} KiB (<= 1024)", grown <= 1024)

# 7. Threads: the GIL is released, so two threads get the same answers as one.
big = rng.standard_normal(400000)
out = [None, None]


def work(i):
    out[i] = gyrf.allan(big, 100.0).dev


ts = [threading.Thread(target=work, args=(i,)) for i in range(2)]
for t in ts:
    t.start()
for t in ts:
    t.join()
check("two threads: identical results", np.array_equal(out[0], out[1]) and np.array_equal(out[0], gyrf.allan(big, 100.0).dev))

check("__version__ is the library's", gyrf.__version__ == capi.gyrf_version_string() and gyrf.__version__.count(".") == 2)
check("help(gyrf.allan) documents the arguments", "taus" in gyrf.allan.__doc__ and "DataError" in gyrf.allan.__doc__)

# Taus are seconds, as in `gyrf allan --taus` and allantools; m= takes factors.
x5 = np.random.default_rng(5).standard_normal(20000)
r = gyrf.allan(x5, 100.0, taus=[1.0, 10.0, 100.0])
check("allan(taus=[1, 10, 100]) means seconds", np.array_equal(r.tau, [1.0, 10.0, 100.0]) and np.array_equal(r.m, [100, 1000, 10000]),
      f"tau {r.tau}")
r = gyrf.allan(x5, 100.0, m=[1, 10, 100])
check("allan(m=[1, 10, 100]) takes averaging factors", np.allclose(r.tau, [0.01, 0.1, 1.0]))
raises("a float scalar for taus is refused, naming taus", ValueError, lambda: gyrf.allan(x5, 100.0, taus=10.0), "taus = 10.0")
raises("a tau off the sample grid is refused, naming it", ValueError, lambda: gyrf.allan(x5, 100.0, taus=[1.0, 0.015]),
       "taus[1] = 0.015 s is not a multiple")
raises("a non-integer factor is refused, naming it", ValueError, lambda: gyrf.allan(x5, 100.0, m=[2.5]), "m[0] = 2.5")
check("octave taus stop at T/10 unless tail=True", gyrf.allan(x5, 100.0).tau.max() <= 20.0 < gyrf.allan(x5, 100.0, tail=True).tau.max())
# The defaults work together: identify() then Filter(model, "rpf").
import warnings  # noqa: E402
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    mdl = gyrf.identify(x5, 100.0)
    drift = gyrf.Filter(mdl, "rpf", particles=100).run(x5)
check("identify() defaults to ML and feeds Filter(model, 'rpf')", mdl.measurement_var >= 0 and drift.shape == x5.shape
      and np.isfinite(drift).all(), f"measurement_var {mdl.measurement_var}, warnings {[str(w.message) for w in caught]}")
yw = gyrf.identify(x5, 100.0, method="yw")
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    gyrf.Filter(yw, "rpf", particles=50).run(x5[:100])
check("a Yule-Walker model (measurement_var 0) filters with a warning, not a failure",
      any("measurement_var = 0" in str(w.message) for w in caught))
raises("Filter: var_v = 0 for a particle filter names measurement_var", ValueError,
       lambda: gyrf.Filter(coef=[0.5], noise_var=1.0, measurement_var=0.0, rate=100.0, method="rpf"), "measurement_var[0] = 0")
raises("Filter: a bad noise_var is named", ValueError,
       lambda: gyrf.Filter(coef=[0.5], noise_var=-1.0, measurement_var=0.0, rate=100.0, method="kf"), "noise_var[0] = -1")
raises("Filter: a non-stationary model is named as coef", ValueError,
       lambda: gyrf.Filter(coef=[1.5], noise_var=1.0, measurement_var=0.0, rate=100.0, method="kf"), "coef: not a finite, stationary")

# imu_params: a six-axis record from Kalibr's continuous model (white density N
# discretised as N / sqrt(dt), random-walk density K as steps K sqrt(dt)), the
# values back within 3 sigma and the densities within 5 %; the files' keys.
rng6 = np.random.default_rng(7)
n6, dt6 = 400_000, 0.01
gN, gK, aN, aK = [1e-3, 1.4e-3, 0.9e-3], [6e-5, 5e-5, 8e-5], [2e-3, 2.5e-3, 1.5e-3], [2e-4, 1.5e-4, 3e-4]
g6 = np.column_stack([n / np.sqrt(dt6) * rng6.standard_normal(n6) + np.cumsum(k * np.sqrt(dt6) * rng6.standard_normal(n6))
                      for n, k in zip(gN, gK)])
a6 = np.column_stack([n / np.sqrt(dt6) * rng6.standard_normal(n6) + np.cumsum(k * np.sqrt(dt6) * rng6.standard_normal(n6))
                      for n, k in zip(aN, aK)])
p6 = gyrf.imu_params(np.arange(n6) * dt6, g6, a6)
ok6 = abs(p6.rate / 100.0 - 1) < 1e-9  # the library's stamp grid, as gyrf imu's
for ax, truth_n, truth_k in zip(p6.gyro + p6.accel, gN + aN, gK + aK):
    ok6 = ok6 and abs(ax.noise_density / truth_n - 1) < 0.05 and abs(ax.noise_density - truth_n) < 3 * ax.noise_density_sigma
    ok6 = ok6 and (not ax.random_walk_resolved or abs(ax.random_walk - truth_k) < 3 * ax.random_walk_sigma)
check("imu_params: every axis's N within 5 % and 3 sigma, K within 3 sigma", ok6,
      [(a.name, a.noise_density, a.random_walk, a.random_walk_sigma) for a in p6.gyro + p6.accel])
check("imu_params: the worst axis in the single fields", abs(p6.gyroscope_noise_density - p6.gyro[1].noise_density) < 1e-15
      and abs(p6.accelerometer_noise_density - p6.accel[1].noise_density) < 1e-15)
try:
    import yaml
    k6 = yaml.safe_load(p6.to_kalibr())
    check("imu_params.to_kalibr(): Kalibr's keys exactly", set(k6) == {"accelerometer_noise_density", "accelerometer_random_walk",
          "gyroscope_noise_density", "gyroscope_random_walk", "rostopic", "update_rate"}, sorted(k6))
    v6 = yaml.safe_load(p6.to_vins().split("\n", 1)[1])
    check("imu_params.to_vins(): density x sqrt(rate)", abs(v6["gyr_n"] / (p6.gyroscope_noise_density * 10) - 1) < 1e-6, v6)
except ImportError:
    pass
check("imu_params.to_openvins() / to_matlab()", p6.to_openvins().startswith("%YAML:1.0\n")
      and "gyroparams('NoiseDensity', [" in p6.to_matlab())
raises("imu_params: neither t nor rate", ValueError, lambda: gyrf.imu_params(None, g6), "give t")
raises("imu_params: inflate < 1", ValueError, lambda: gyrf.imu_params(None, g6, rate=100, inflate=0.5), "inflate")
check("imu_params: every format of the library's table", set(gyrf.imu.formats()) >= {"kalibr", "openvins", "vins", "matlab",
      "json", "orbslam3", "basalt"} and all(p6.write(f) for f in gyrf.imu.formats()), gyrf.imu.formats())
raises("imu_params: an unknown format names the known ones", ValueError, lambda: p6.write("rovio"), "kalibr, openvins")
raises("imu_params: a non-finite sample is a DataError naming it", gyrf.DataError,
       lambda: gyrf.imu_params(None, np.r_[g6[:5000, 0], np.nan], rate=100), "sample 5000")

# gyrf.read on flight logs: a PX4 ULog's sensor_combined and an ArduPilot
# DataFlash log's GYR+ACC, bit for bit as their reference readers read them
# (pyulog's and pymavlink DFReader's readings, committed beside the fixtures).
import json  # noqa: E402
import warnings  # noqa: E402

fixtures = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fixtures")
with warnings.catch_warnings(record=True) as said:
    warnings.simplefilter("always")
    rec = gyrf.read(os.path.join(fixtures, "ulog", "sample_log_small.ulg"))
ref = json.load(open(os.path.join(fixtures, "ulog", "expected", "sample_log_small.pyulog.json")))["topics"]["sensor_combined/0"]
check("gyrf.read(ULog): sensor_combined's stamps (us) and six axes as pyulog reads them",
      np.array_equal(rec.t_ns, np.array(ref["timestamp"], dtype=np.int64) * 1000)
      and np.array_equal(rec.gyro, np.array([ref[f"gyro_rad[{i}]"] for i in range(3)]).T)
      and np.array_equal(rec.accel, np.array([ref[f"accelerometer_m_s2[{i}]"] for i in range(3)]).T),
      f"{len(rec)} samples")
check("gyrf.read(ULog): the dropout said as a warning", any("dropped data 1 times" in str(w.message) for w in said))
with warnings.catch_warnings(record=True):
    warnings.simplefilter("always")
    rec = gyrf.read(os.path.join(fixtures, "dataflash", "gyr_acc_isb.bin"), topic="GYR+ACC/1")
ref = json.load(open(os.path.join(fixtures, "dataflash", "expected", "gyr_acc_isb.bin.dfreader.json")))["topics"]
check("gyrf.read(DataFlash, topic='GYR+ACC/1'): SampleUS and six axes as DFReader reads them",
      np.array_equal(rec.t_ns, np.array(ref["GYR/1"]["SampleUS"], dtype=np.int64) * 1000)
      and np.array_equal(rec.gyro, np.array(ref["GYR/1"]["gyro"])) and np.array_equal(rec.accel, np.array(ref["ACC/1"]["accel"])),
      f"{len(rec)} samples")
raises("gyrf.read(DataFlash): an absent topic names the log's", ValueError,
       lambda: gyrf.read(os.path.join(fixtures, "dataflash", "pymavlink_test.BIN"), topic="GYR"), "IMU/1")

print(f"1..{len(results)}")
sys.exit(0 if all(results) else 1)

"""gyrf: MEMS gyro drift modelling, filtering and Allan analysis (libgyrf).

Three lines from a numpy array of static gyro output to a drift model, its
filtered drift and its noise terms::

    import gyrf
    model = gyrf.identify(x, rate=100.0, method="ml")
    drift = gyrf.Filter(model, method="rpf", particles=200, seed=1).run(x)
    print(gyrf.allan(x, rate=100.0).noise["N"])

Everything runs in the C library (same numbers as its C API, bit for bit); the
GIL is released during identification, Allan analysis and block filtering, so
Python threads can run several at once. Errors are exceptions carrying the
library's message: ValueError (bad argument), gyrf.DataError (non-finite or too
few samples; also a ValueError), MemoryError, OSError, gyrf.Error (the rest; a
RuntimeError). The low-level classes are in gyrf.capi.
"""
import os
import warnings
from dataclasses import dataclass, field
from typing import Dict, Optional, Tuple

import numpy as np

from . import capi
from ._capi import DataError, Error  # created by the C module at import

__version__ = capi.gyrf_version_string()
__all__ = ["identify", "Model", "Filter", "allan", "AllanResult", "read", "BagRecording", "imu_params", "ImuParams",
           "AxisParams", "batch", "Error", "DataError", "capi", "__version__"]

def _family(name_of):
    """{name: value} of an enumerated library family, from its C name function
    (values 0, 1, ... up to the first without a name): a value the library
    adds is accepted here without an edit."""
    table, value = {}, 0
    while (name := name_of(value)) is not None:
        table[name] = value
        value += 1
    return table


_AR_METHODS = _family(capi.gyrf_ar_method_name)
_DETREND = _family(capi.gyrf_detrend_name)
_OUTLIERS = _family(capi.gyrf_outlier_mode_name)
_CRITERIA = _family(capi.gyrf_criterion_name)
_FILTERS = _family(capi.gyrf_method_name)
_RESAMPLERS = _family(capi.gyrf_resampler_name)
_STATS = _family(capi.gyrf_allan_stat_name)
_TAUS = {"octave": capi.GYRF_ALLAN_TAUS_OCTAVE, "decade": capi.GYRF_ALLAN_TAUS_DECADE,
         "all": capi.GYRF_ALLAN_TAUS_ALL}
_FIT_FIGURES = {"chi2_per_dof": capi.GYRF_FIT_CHI2_PER_DOF, "dof": capi.GYRF_FIT_DOF,
                "model_error": capi.GYRF_FIT_MODEL_ERROR, "median_rel_error": capi.GYRF_FIT_MEDIAN_REL_ERROR,
                "worst_ratio": capi.GYRF_FIT_WORST_RATIO, "tau_min": capi.GYRF_FIT_TAU_MIN,
                "tau_max": capi.GYRF_FIT_TAU_MAX}
_TERMS = {"Q": capi.GYRF_NOISE_Q, "N": capi.GYRF_NOISE_N, "B": capi.GYRF_NOISE_B,
          "K": capi.GYRF_NOISE_K, "R": capi.GYRF_NOISE_R}


def _is_particle(method):
    return capi.gyrf_method_is_particle(_choice(_FILTERS, method, "filter method")) == 1


def _choice(table, value, what):
    try:
        return table[value.lower() if isinstance(value, str) else value]
    except (KeyError, AttributeError):
        raise ValueError(f"unknown {what} {value!r}; one of {', '.join(sorted(table))}") from None


def _samples(x, what="x"):
    """x as a 1-D float64 array (converted if needed); empty input is a ValueError."""
    a = np.ascontiguousarray(x, dtype=np.float64)
    if a.ndim != 1:
        raise ValueError(f"{what} must be one-dimensional, got shape {a.shape}")
    if a.size == 0:
        raise ValueError(f"{what} is empty")
    return a


@dataclass
class Model:
    """An identified AR(p) drift model: z_k = sum a_i z_{k-i} + w_k, y_k = z_k + v_k.

    coef: a_1..a_p (numpy array); noise_var: var_w; measurement_var: var_v (0
    unless method "ml"); rate: sample rate in Hz; mean: the mean (or line value)
    removed before fitting, in the input unit. Other results (standard errors,
    Ljung-Box, ADF, Jarque-Bera, roots, outliers) are attributes too.
    """
    coef: np.ndarray
    noise_var: float
    measurement_var: float
    rate: float
    mean: float = 0.0
    trend_slope: float = 0.0
    coef_se: np.ndarray = field(default_factory=lambda: np.empty(0))
    noise_var_se: float = float("nan")
    measurement_var_se: float = float("nan")
    loglik: float = float("nan")
    aic: float = float("nan")
    bic: float = float("nan")
    ljung_box: Tuple[float, float, int] = (float("nan"), float("nan"), 0)
    adf: Tuple[float, float, int] = (float("nan"), float("nan"), 0)
    jarque_bera: Tuple[float, float] = (float("nan"), float("nan"))
    roots_modulus: np.ndarray = field(default_factory=lambda: np.empty(0))
    stationary: bool = True
    outliers: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.uintp))
    residuals: np.ndarray = field(default_factory=lambda: np.empty(0))

    @property
    def order(self) -> int:
        """The AR order p."""
        return len(self.coef)


def identify(x, rate, method="ml", order=0, max_order=10, criterion="bic", detrend="mean",
             outliers="flag", outlier_threshold=None, outlier_window=None) -> Model:
    """Identify an AR drift model from static gyro output.

    x: 1-D array of samples (any unit U; any dtype numpy converts to float64).
    rate: sample rate in Hz. method: "ml" (default: exact maximum likelihood of
    AR(p) + white measurement noise, the model every filter takes), "yw"
    (Yule-Walker), "burg" or "ls" (these three put no variance in the
    measurement noise: measurement_var = 0). order: a fixed
    p (1..64), or 0 to select by criterion ("bic" or "aic") up to max_order.
    detrend: "none", "mean" or "linear". outliers: "off", "flag", "replace" or
    "reject" (Hampel filter; threshold in robust sds, window half-width in
    samples). Returns a Model. Raises ValueError (bad settings), gyrf.DataError
    (non-finite or too few samples), gyrf.Error (numerical failure).
    """
    a = _samples(x)
    ar = capi.gyrf_ar()
    ar.set_param(capi.GYRF_AR_PARAM_METHOD, _choice(_AR_METHODS, method, "method"))
    ar.set_param(capi.GYRF_AR_PARAM_ORDER, order)
    ar.set_param(capi.GYRF_AR_PARAM_MAX_ORDER, max_order)
    ar.set_param(capi.GYRF_AR_PARAM_CRITERION, _choice(_CRITERIA, criterion, "criterion"))
    ar.set_param(capi.GYRF_AR_PARAM_DETREND, _choice(_DETREND, detrend, "detrend"))
    ar.set_param(capi.GYRF_AR_PARAM_OUTLIERS, _choice(_OUTLIERS, outliers, "outlier mode"))
    if outlier_threshold is not None:
        ar.set_param(capi.GYRF_AR_PARAM_OUTLIER_THRESHOLD, outlier_threshold)
    if outlier_window is not None:
        ar.set_param(capi.GYRF_AR_PARAM_OUTLIER_WINDOW, outlier_window)
    ar.identify(a, float(rate))
    g = ar.get
    return Model(
        coef=ar.get_array(capi.GYRF_AR_COEF), noise_var=g(capi.GYRF_AR_NOISE_VAR),
        measurement_var=g(capi.GYRF_AR_MEASUREMENT_VAR), rate=g(capi.GYRF_AR_RATE_HZ),
        mean=g(capi.GYRF_AR_MEAN), trend_slope=g(capi.GYRF_AR_TREND_SLOPE),
        coef_se=ar.get_array(capi.GYRF_AR_COEF_SE), noise_var_se=g(capi.GYRF_AR_NOISE_VAR_SE),
        measurement_var_se=g(capi.GYRF_AR_MEASUREMENT_VAR_SE), loglik=g(capi.GYRF_AR_LOGLIK),
        aic=g(capi.GYRF_AR_AIC), bic=g(capi.GYRF_AR_BIC),
        ljung_box=(g(capi.GYRF_AR_LJUNG_BOX_Q), g(capi.GYRF_AR_LJUNG_BOX_P), int(g(capi.GYRF_AR_LJUNG_BOX_LAGS))),
        adf=(g(capi.GYRF_AR_ADF_STAT), g(capi.GYRF_AR_ADF_P), int(g(capi.GYRF_AR_ADF_LAGS))),
        jarque_bera=(g(capi.GYRF_AR_JB_STAT), g(capi.GYRF_AR_JB_P)),
        roots_modulus=ar.get_array(capi.GYRF_AR_ROOTS_MODULUS), stationary=bool(g(capi.GYRF_AR_STATIONARY)),
        outliers=ar.outlier_indices(), residuals=ar.get_array(capi.GYRF_AR_RESIDUALS))


class Filter:
    """A streaming drift estimator for one or more axes.

    Filter(model, method="rpf", particles=200, seed=1, ...): model is a Model
    (one axis) or a sequence of Models (one per axis, padded to a common order);
    or pass coef=, noise_var=, measurement_var=, rate= directly. method: "kf",
    "ukf", "pf", "rpf" (the paper's regularized PF) or "opf". particles, seed,
    resampler ("systematic", "stratified", "multinomial", "residual") and
    ess_threshold apply to the particle methods. The same seed, settings and
    samples give bit-identical output.

    push(t, y): one sample per axis at time t (s; a gap of k periods runs k-1
    predictions, or one restart from the prior past the model's horizon). run(y): a block (n,) or (n, axes) of evenly spaced samples;
    returns the filtered drift, same shape (GIL released). estimate: the last
    axis-0 state (drift, drift_std, compensated, ess, resamples, samples,
    gap_steps, predicted_steps, prior_resets); estimate_axis(i) for others. Models identified with the mean
    removed filter x - model.mean: run() subtracts it and adds it back.
    """

    def __init__(self, model=None, method="rpf", particles=200, seed=1, resampler=None,
                 ess_threshold=None, coef=None, noise_var=None, measurement_var=None, rate=None,
                 force_nonstationary=False):
        if model is not None:
            models = [model] if isinstance(model, Model) else list(model)
            p = max(m.order for m in models)
            coef = np.array([np.pad(m.coef, (0, p - m.order)) for m in models])
            noise_var = [m.noise_var for m in models]
            measurement_var = [m.measurement_var for m in models]
            if _is_particle(method) and any(not v > 0 for v in measurement_var):
                # An identified model with no measurement noise (ML put none
                # there, or a Yule-Walker/Burg/LS fit): the particle weights
                # need some, so a floor of 1e-6 var(w), as the gyrf tool does.
                warnings.warn("the model has measurement_var = 0; the particle filter uses 1e-6 * noise_var "
                              "(identify with method='ml' to estimate it)", stacklevel=2)
                measurement_var = [v if v > 0 else 1e-6 * w for v, w in zip(measurement_var, noise_var)]
            rate = models[0].rate
            self.offset = np.array([m.mean for m in models])
        elif coef is None or noise_var is None or measurement_var is None or rate is None:
            raise ValueError("Filter needs a model, or coef, noise_var, measurement_var and rate")
        else:
            self.offset = None
        coef = np.atleast_2d(np.asarray(coef, dtype=np.float64))
        axes = coef.shape[0]
        var_w = np.broadcast_to(np.asarray(noise_var, dtype=np.float64), (axes,))
        var_v = np.broadcast_to(np.asarray(measurement_var, dtype=np.float64), (axes,))
        if self.offset is None:
            self.offset = np.zeros(axes)
        self.method = method
        self._g = capi.gyrf_estimator(_choice(_FILTERS, method, "filter method"), coef, var_w, var_v,
                                      float(rate), int(bool(force_nonstationary)))
        self.axes = axes
        if _is_particle(method):
            self._g.set_param(capi.GYRF_PARAM_PARTICLES, particles)
            self._g.set_param(capi.GYRF_PARAM_SEED, seed)
            if resampler is not None:
                self._g.set_param(capi.GYRF_PARAM_RESAMPLER, _choice(_RESAMPLERS, resampler, "resampler"))
            if ess_threshold is not None:
                self._g.set_param(capi.GYRF_PARAM_ESS_THRESHOLD, ess_threshold)

    def push(self, t, y):
        """Push one sample (a number, or one per axis) taken at t seconds."""
        self._g.push_sample(float(t), np.atleast_1d(np.asarray(y, dtype=np.float64)) - self.offset)

    def run(self, y):
        """Filter a block of evenly spaced samples; returns the drift (same shape as y)."""
        a = np.ascontiguousarray(y, dtype=np.float64)
        if a.size == 0:
            raise ValueError("y is empty")
        shaped = a.reshape(-1, self.axes) if a.ndim == 1 and self.axes > 1 else a
        out = self._g.push_block(shaped - (self.offset if shaped.ndim == 2 else self.offset[0]))
        return (out + (self.offset if shaped.ndim == 2 else self.offset[0])).reshape(a.shape)

    def reset(self):
        """Back to the prior (and the seed's first draw)."""
        self._g.reset()

    def estimate_axis(self, axis):
        """The current state of one axis: drift, drift_std, compensated, ess, resamples, samples,
        gap_steps (missing periods), predicted_steps (prediction-only steps run for them) and
        prior_resets (gaps past the model's horizon, bridged by one restart from the prior)."""
        s = self._g.estimate(axis)
        return _State(s.drift + self.offset[axis], s.drift_std, s.compensated, s.ess, int(s.resamples),
                      int(s.samples), int(s.gap_steps), int(s.predicted_steps), int(s.prior_resets))

    @property
    def estimate(self):
        """The current state of axis 0 (see estimate_axis)."""
        return self.estimate_axis(0)


@dataclass(frozen=True)
class _State:
    drift: float
    drift_std: float
    compensated: float
    ess: float
    resamples: int
    samples: int
    gap_steps: int
    predicted_steps: int
    prior_resets: int


@dataclass
class AllanResult:
    """Allan analysis of one series: numpy arrays per tau and the IEEE 952 noise terms.

    tau (s), dev (U/s; TDEV in U), ci_low, ci_high (confidence interval at
    ci_level), edf, count, alpha (noise type), m (averaging factors); skipped: the
    requested factors that did not fit. noise: {"Q", "N", "B", "K", "R"} -> (value,
    sigma) from the weighted least-squares fit, in the rate's base units
    (Q in U*s, N in U*sqrt(s), B in U, K in U/sqrt(s), R in U/s);
    noise_slopes: the same read off the slope asymptotes. noise_bounds: term ->
    (resolved, upper): whether the record resolves the fitted term, else an
    upper bound on it (NaN when resolved). model_dev: the fitted curve at each
    tau. bias_instability: the datasheet reading (floor of the curve / 0.664, U),
    {"value", "tau", "ci_low", "ci_high", "resolved"}. fit: {"chi2_per_dof",
    "dof", "model_error", "median_rel_error", "worst_ratio", "tau_min",
    "tau_max"}: how well the fitted curve follows the data.
    """
    stat: str
    tau: np.ndarray
    dev: np.ndarray
    ci_low: np.ndarray
    ci_high: np.ndarray
    edf: np.ndarray
    count: np.ndarray
    alpha: np.ndarray
    m: np.ndarray
    skipped: np.ndarray
    noise: Dict[str, Tuple[float, float]]
    noise_slopes: Dict[str, Tuple[float, float]]
    ci_level: float
    noise_bounds: Dict[str, Tuple[bool, float]]
    model_dev: np.ndarray
    bias_instability: Dict[str, float]
    fit: Dict[str, float]


def allan(x, rate, stat="oadev", taus="octave", input="rate", ci=0.683, m=None, tail=False) -> AllanResult:
    """Allan-family deviation of x with confidence intervals and noise terms.

    x: 1-D array (rate samples in U/s, or angle in U with input="angle"); rate:
    sample rate in Hz; stat: "oadev", "adev", "mdev", "hdev", "ohdev", "tdev",
    "totdev" or "mtotdev" (no noise terms are read from MTOTDEV, see
    gyrf-allan.h); taus: "octave", "decade", "all", an int (points per decade) or a
    sequence of taus in seconds (each a multiple of 1/rate), as `gyrf allan
    --taus` and allantools take them; m: instead of taus, a sequence of
    averaging factors (positive integers). The generated sets stop at T/10 of
    the record; tail=True goes on to the statistic's limit (no noise term
    rests on a tau with EDF < 5 either way). ci: confidence level of the
    intervals. Runs with the GIL released. Raises ValueError naming the
    argument at fault (bad settings), gyrf.DataError (NaN/Inf, naming the
    index; fewer than 3 samples).
    """
    a = _samples(x)
    rate = float(rate)
    h = capi.gyrf_allan()
    if not (np.isfinite(rate) and rate > 0):
        h.compute(a, rate)  # the library's ValueError (with .status), naming rate_hz
    h.set_param(capi.GYRF_ALLAN_PARAM_STAT, _choice(_STATS, stat, "statistic"))
    h.set_param(capi.GYRF_ALLAN_PARAM_INPUT, _choice({"rate": capi.GYRF_ALLAN_INPUT_RATE,
                                                      "angle": capi.GYRF_ALLAN_INPUT_ANGLE}, input, "input"))
    h.set_param(capi.GYRF_ALLAN_PARAM_CI_LEVEL, ci)
    if tail:
        h.set_param(capi.GYRF_ALLAN_PARAM_TAU_LIMIT, 0.5)
    if m is not None:
        if not (isinstance(taus, str) and taus == "octave"):
            raise ValueError("taus and m: give one of them (taus in seconds, m as averaging factors)")
        factors = np.atleast_1d(np.asarray(m, dtype=np.float64))
        for i, v in enumerate(factors):
            if not (np.isfinite(v) and v >= 1 and v == np.floor(v)):
                raise ValueError(f"m[{i}] = {m[i]!r}: averaging factors are positive integers (for seconds use taus=)")
        h.set_taus(factors)
        h.set_param(capi.GYRF_ALLAN_PARAM_TAUS, capi.GYRF_ALLAN_TAUS_EXPLICIT)
    elif isinstance(taus, str):
        h.set_param(capi.GYRF_ALLAN_PARAM_TAUS, _choice(_TAUS, taus, "tau spacing"))
    elif np.isscalar(taus):
        if isinstance(taus, (bool, np.bool_)) or not isinstance(taus, (int, np.integer)):
            raise ValueError(f"taus = {taus!r}: a single number means points per decade and must be an int; "
                             "for one tau in seconds pass a sequence, taus=[t]")
        h.set_param(capi.GYRF_ALLAN_PARAM_TAUS, capi.GYRF_ALLAN_TAUS_PER_DECADE)
        h.set_param(capi.GYRF_ALLAN_PARAM_POINTS_PER_DECADE, taus)
    else:
        seconds = np.atleast_1d(np.asarray(taus, dtype=np.float64))
        factors = np.rint(seconds * rate)
        for i, (t, f) in enumerate(zip(seconds, factors)):
            if not (np.isfinite(t) and t > 0):
                raise ValueError(f"taus[{i}] = {taus[i]!r}: taus are positive times in seconds")
            if f < 1 or abs(f - t * rate) > 1e-6 * max(1.0, f):
                raise ValueError(f"taus[{i}] = {taus[i]!r} s is not a multiple of the sample period {1 / rate:g} s "
                                 "(averaging factors go in m=)")
        h.set_taus(factors)
        h.set_param(capi.GYRF_ALLAN_PARAM_TAUS, capi.GYRF_ALLAN_TAUS_EXPLICIT)
    h.compute(a, rate)
    arr = h.get_array

    def terms(method):
        out = {}
        for k, t in _TERMS.items():
            try:
                out[k] = tuple(h.noise(method, t))
            except Error as e:  # this curve does not show the term (slope method): no value
                if e.status != capi.GYRF_E_NUMERICAL:
                    raise
                out[k] = (float("nan"), float("nan"))
        return out

    return AllanResult(stat=stat, tau=arr(capi.GYRF_ALLAN_TAU), dev=arr(capi.GYRF_ALLAN_DEV),
                       ci_low=arr(capi.GYRF_ALLAN_CI_LOW), ci_high=arr(capi.GYRF_ALLAN_CI_HIGH),
                       edf=arr(capi.GYRF_ALLAN_EDF), count=arr(capi.GYRF_ALLAN_COUNT),
                       alpha=arr(capi.GYRF_ALLAN_ALPHA), m=arr(capi.GYRF_ALLAN_AF),
                       skipped=arr(capi.GYRF_ALLAN_SKIPPED_AF), noise=terms(capi.GYRF_NOISE_FIT),
                       noise_slopes=terms(capi.GYRF_NOISE_SLOPES), ci_level=ci,
                       noise_bounds={k: (bool(r), u) for k, t in _TERMS.items() for r, u in [h.noise_bound(t)]},
                       model_dev=arr(capi.GYRF_ALLAN_MODEL_DEV),
                       bias_instability={"value": h.fit_get(capi.GYRF_FIT_BIAS_INSTABILITY),
                                         "tau": h.fit_get(capi.GYRF_FIT_BIAS_INSTABILITY_TAU),
                                         "ci_low": h.fit_get(capi.GYRF_FIT_BIAS_INSTABILITY_LOW),
                                         "ci_high": h.fit_get(capi.GYRF_FIT_BIAS_INSTABILITY_HIGH),
                                         "resolved": h.fit_get(capi.GYRF_FIT_BIAS_INSTABILITY_RESOLVED) == 1.0},
                       fit={name: h.fit_get(key) for name, key in _FIT_FIGURES.items()})


class BagRecording:
    """The IMU samples of one bag topic, from :func:`read`. Unpacks as
    ``t, gyro, accel = gyrf.read(...)``.

    Attributes: ``t`` (float64 [n], s since the epoch: the message header
    stamps, about 0.2 us resolution), ``t_ns`` (int64 [n], the same stamps exact
    in ns), ``gyro`` (float64 [n, 3], rad/s), ``accel`` (float64 [n, 3], m/s^2;
    None when the message type has no accelerometer), ``channels`` and
    ``units`` (names and units of the library's channels), ``rate`` (Hz, the
    library's sample grid of the stamps, as ``gyrf`` reads it; NaN where no
    grid fits), ``gaps`` and ``lost`` (holes of that grid with samples lost,
    and how many: a ROS 1 header.seq tells them from ``stalls``, holes where
    the sensor paused), ``stamps_back`` and
    ``stamps_repeated`` (stamps before, or equal to, the previous one: kept in
    file order, counted), ``notes`` (lines where the bag's index or summary
    disagreed with what was read, each also issued as a RuntimeWarning:
    "... the bag's index says 943 messages on /imu, 1000 were read").
    """

    def __init__(self, t_ns, values, channels, units, counters, notes=""):
        self.t_ns = t_ns
        self.t = t_ns.astype(np.float64) * 1e-9
        self.gyro = values[:, 0:3]
        self.accel = values[:, 3:6] if values.shape[1] >= 6 else None
        self.channels = channels
        self.units = units
        self.gaps, self.lost, self.stamps_back, self.stamps_repeated, self.rate, self.stalls = counters
        self.notes = [line for line in notes.split("\n") if line]
        for line in self.notes:
            warnings.warn(line, RuntimeWarning, stacklevel=3)

    def __iter__(self):
        return iter((self.t, self.gyro, self.accel))

    def __len__(self):
        return len(self.t_ns)


def stamp_grid(t):
    """The sample grid behind time stamps t (1-D, s, non-decreasing), from the
    library's one estimator (gyrf_stamp_grid_fit_s, the one ``gyrf`` uses):
    a dict with rate_hz, jitter_rms_periods, jitter_max_s, late_stamps,
    longest_step_s, gaps, missing_samples, largest_gap_samples,
    largest_gap_index, stalls, stall_periods, longest_stall_s, host_bursts,
    sequence_counter, samples. Stamps that go back, span no time or change
    rate raise ValueError naming the stamp."""
    a = np.ascontiguousarray(t, dtype=np.float64)
    if a.ndim != 1:
        raise ValueError("stamp_grid: t must be 1-D")
    return capi.stamp_grid(a)


def read(path, topic=None, field=None) -> BagRecording:
    """Reads a bag's IMU topic: an MCAP file, a ROS 1 .bag, a ROS 2 .db3 or a
    ROS 2 bag folder, with no ROS installation; or a flight log's: a PX4 ULog
    (.ulg: "sensor_combined", "sensor_gyro/1", "sensor_imu_fifo", ...) or an
    ArduPilot DataFlash log (.bin: "IMU", "IMU/1", "GYR+ACC", "ISB_GYR", ...;
    docs/bags.md lists the topics).

    topic: the topic (default: the only sensor_msgs/Imu topic; a flight
    log's sensor_combined or IMU; a bag with several, or none, raises
    ValueError listing its topics with their types and counts). field: in a vendor message type, the gyro vector's field
    (e.g. "imu.angular_velocity"; default: found by name). Values are exactly
    those the bag holds; see :class:`BagRecording`. Errors: OSError (no such
    file), gyrf.DataError (not a bag, corrupt: the message names the file and
    the offset or message; a topic with no messages), ValueError (topic),
    gyrf.Error (unsupported compression or encoding).
    """
    path = os.fsdecode(os.fspath(path))  # str, bytes or PathLike; a name that is not UTF-8 keeps its bytes
    if "\0" in path:
        raise ValueError(f"{path!r}: a path cannot hold a NUL byte")
    for what, text in (("path", path), ("topic", topic or ""), ("field", field or "")):
        if "?" in text or "&" in text:
            raise ValueError("%s %r contains '?' or '&', which a bag source cannot carry" % (what, text))
    options = []
    if topic:
        options.append("topic=" + topic)
    if field:
        options.append("field=" + field)
    uri = "bag:" + path + ("?" + "&".join(options) if options else "")
    rec = BagRecording(*capi.read_source(uri))
    if len(rec) == 0:  # as gyrf reads a bag: an IMU topic without a message is no recording
        raise DataError(f"{path}: the topic has no messages")
    return rec


from .imu import AxisParams, ImuParams, imu_params  # noqa: E402 (uses allan above)
from . import batch  # noqa: E402 (gyrf.batch.characterize; pandas imported when used)
from .monitor import Monitor  # noqa: E402 (the health monitor)

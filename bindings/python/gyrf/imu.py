"""gyrf.imu_params: IMU noise parameters for estimators, from a static record.

A thin face of the library's characterisation (gyrf-imu.h), the one `gyrf imu`
runs: per axis the weighted IEEE 952 fit of the overlapping Allan deviation
(octave taus), N, K and the bias instability in SI with their 1-sigma or upper
bound, the length verdict, the closed-loop check; the worst axis (or the mean)
in single-valued fields; every parameter file written by the library's table
of formats, byte for byte what `gyrf imu` writes for the same samples
(docs/imu-params.md). What stays here: argument handling and the dataclasses.
"""
import math
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np

from . import capi

_UNITS = {"deg/s": capi.GYRF_IMU_DEG_S, "rad/s": capi.GYRF_IMU_RAD_S}


def formats() -> Dict[str, str]:
    """The library's output formats: name -> the file name gyrf imu writes it to."""
    out = {}
    i = 0
    while capi.gyrf_imu_format_name(i) is not None:
        out[capi.gyrf_imu_format_name(i)] = capi.gyrf_imu_format_file_name(i)
        i += 1
    return out


@dataclass
class AxisParams:
    """One axis: noise density N (u/sqrt(Hz), u = rad/s or m/s^2) and random walk K
    (u/s/sqrt(Hz)) with their sigmas; *_resolved False: the record does not resolve
    the term and `*_upper` bounds it. bias_instability: the Allan floor / 0.664 (u),
    at bias_instability_tau (s); NaN tau when the curve has no floor (then the
    value is an upper bound). hours_for_random_walk_20pct: NaN when long enough.
    allan: the curves in SI ("tau", "dev", "ci_low", "ci_high", "edf",
    "model_dev", "simulated_dev")."""
    name: str
    sensor: str  # "gyroscope" or "accelerometer"
    noise_density: float
    noise_density_sigma: float
    random_walk: float
    random_walk_sigma: float
    random_walk_resolved: bool
    random_walk_upper: float
    bias_instability: float
    bias_instability_tau: float
    fit_median_rel_error: float
    noise_density_resolved: bool = True
    noise_density_upper: float = float("nan")
    hours_for_random_walk_20pct: float = float("nan")
    closed_loop_median_rel_error: float = float("nan")
    closed_loop_worst_ratio: float = float("nan")
    allan: Dict[str, np.ndarray] = field(default_factory=dict)


@dataclass
class ImuParams:
    """The parameters of a six-axis (or gyro-only) IMU. rate: Hz; choice: "worst"
    or "mean" (what single-valued fields hold); inflate: the factor every written
    value is multiplied by (recorded in each file's comments); warnings: what
    the files' comments warn about."""
    rate: float
    samples: int
    gyro: List[AxisParams]
    accel: List[AxisParams]
    choice: str
    inflate: float
    warnings: List[str]
    _handle: object = field(repr=False)

    def _chosen(self, sensor, term):
        choice = capi.GYRF_IMU_WORST if self.choice == "worst" else capi.GYRF_IMU_MEAN
        return capi.imu_chosen(self._handle, sensor, term, choice)["value"] * self.inflate

    @property
    def gyroscope_noise_density(self):
        return self._chosen(capi.GYRF_IMU_GYROSCOPE, capi.GYRF_IMU_NOISE_DENSITY)

    @property
    def gyroscope_random_walk(self):
        return self._chosen(capi.GYRF_IMU_GYROSCOPE, capi.GYRF_IMU_RANDOM_WALK)

    @property
    def accelerometer_noise_density(self):
        return self._chosen(capi.GYRF_IMU_ACCELEROMETER, capi.GYRF_IMU_NOISE_DENSITY)

    @property
    def accelerometer_random_walk(self):
        return self._chosen(capi.GYRF_IMU_ACCELEROMETER, capi.GYRF_IMU_RANDOM_WALK)

    def write(self, fmt: str) -> str:
        """The text of one of formats() ("kalibr", "orbslam3", ...); ValueError for another name."""
        return capi.imu_write(self._handle, fmt)

    def to_kalibr(self) -> str:
        return self.write("kalibr")

    def to_openvins(self) -> str:
        return self.write("openvins")

    def to_vins(self) -> str:
        return self.write("vins")

    def to_matlab(self) -> str:
        return self.write("matlab")

    def to_orbslam3(self) -> str:
        return self.write("orbslam3")

    def to_basalt(self) -> str:
        return self.write("basalt")

    def to_json(self) -> str:
        return self.write("json")

    def report(self, path=None, title=None) -> str:
        """The report page (gyrf_imu_report: one self-contained HTML file with the
        plots, the terms with their intervals, the warnings and every parameter
        file; the same bytes as gyrf imu --report for the same record). Written
        to path when given; returned either way. title None: the library's."""
        text = capi.imu_report(self._handle, title)
        if path is not None:
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        return text


def _axis(d, sensor):
    n, k = d["noise_density"], d["random_walk"]
    return AxisParams(name=d["name"], sensor=sensor, noise_density=n["value"], noise_density_sigma=n["sigma"],
                      random_walk=k["value"], random_walk_sigma=k["sigma"] if k["resolved"] else float("nan"),
                      random_walk_resolved=k["resolved"], random_walk_upper=k["upper"],
                      bias_instability=d["bias_instability"],
                      bias_instability_tau=d["bias_instability_tau"] if d["bias_instability_resolved"] else float("nan"),
                      fit_median_rel_error=d["fit_median_rel_error"], noise_density_resolved=n["resolved"],
                      noise_density_upper=n["upper"], hours_for_random_walk_20pct=d["hours_for_random_walk_20pct"],
                      closed_loop_median_rel_error=d["loop_median_rel_error"],
                      closed_loop_worst_ratio=d["loop_worst_ratio"],
                      allan={key: d[key] for key in ("tau", "dev", "ci_low", "ci_high", "edf", "model_dev",
                                                      "simulated_dev")})


def _columns(values, what, n):
    a = np.asarray(values, dtype=np.float64)
    if a.ndim == 1:
        a = a[:, None]
    if a.ndim != 2:
        raise ValueError(f"{what}: an (n,) or (n, axes) array")
    if n is not None and a.shape[0] != n:
        raise ValueError(f"{what} has {a.shape[0]} rows, gyro {n}")
    return [np.ascontiguousarray(a[:, i]) for i in range(a.shape[1])]


def imu_params(t, gyro, accel=None, rate=None, choice="worst", inflate=1.0, topic=None, gyro_unit="rad/s",
               names=None, file="gyrf.imu_params input", closed_loop=True, seed=1) -> ImuParams:
    """IMU noise parameters of a static record.

    t: time stamps in s (n,), or None with rate given; with both, the stamps'
    grid gives the data's rate and `rate` is the sensor's, checked against it
    (as `gyrf imu --time-column ... --rate`). gyro: (n, 3) or (n,) in gyro_unit
    ("rad/s", the ROS convention, or "deg/s"); accel: (n, 3) in m/s^2 or None.
    choice: "worst" (default) or "mean" for single-valued fields; inflate >= 1
    multiplies every written value (and says so in each file); topic: Kalibr's
    rostopic (None: a comment asks for it); names: the axes' names (default
    gx, gy, gz, ax, ay, az); file: what the files say they were written from;
    closed_loop, seed: the closed-loop check, as gyrf imu's --seed.
    Returns an ImuParams (.write(fmt), .to_kalibr(), ...). Raises ValueError
    for bad arguments, gyrf.DataError for too few or non-finite samples.
    """
    if choice not in ("worst", "mean"):
        raise ValueError(f"choice = {choice!r}: 'worst' or 'mean'")
    if gyro_unit not in _UNITS:
        raise ValueError(f"gyro_unit = {gyro_unit!r}: 'rad/s' or 'deg/s'")
    gyro_cols = _columns(gyro, "gyro", None)
    n = gyro_cols[0].shape[0]
    accel_cols = _columns(accel, "accel", n) if accel is not None else []
    default = [f"g{c}" for c in "xyz"][:len(gyro_cols)] + [f"a{c}" for c in "xyz"][:len(accel_cols)]
    default += [f"axis{i}" for i in range(len(default), len(gyro_cols) + len(accel_cols))]
    names = list(names) if names is not None else default
    if len(names) != len(gyro_cols) + len(accel_cols):
        raise ValueError(f"names: {len(gyro_cols) + len(accel_cols)} expected, got {len(names)}")
    stamps = np.zeros(0)
    if t is not None:
        stamps = np.ascontiguousarray(np.asarray(t, dtype=np.float64))
        if stamps.ndim != 1 or stamps.shape[0] != n:
            raise ValueError("t: one stamp per gyro row")
    elif rate is None:
        raise ValueError("give t (time stamps in s) or rate (Hz)")
    sensor_rate = float(rate) if rate is not None and t is not None else 0.0
    data_rate = float(rate) if t is None else 1.0
    handle = capi.imu_new(0 if choice == "worst" else 1, float(inflate), float(seed), 1 if closed_loop else 0)
    data_rate = capi.imu_set_record(handle, file, topic or "", data_rate, 0, sensor_rate, stamps)
    units = [_UNITS[gyro_unit]] * len(gyro_cols) + [capi.GYRF_IMU_M_S2] * len(accel_cols)
    for name, unit, column in zip(names, units, gyro_cols + accel_cols):
        capi.imu_add_axis(handle, name, unit, column)
    axes = capi.imu_axes(handle)
    warnings = [w for w in capi.imu_warnings(handle).split("\n") if w]
    return ImuParams(rate=data_rate, samples=n,
                     gyro=[_axis(d, "gyroscope") for d in axes if not d["accelerometer"]],
                     accel=[_axis(d, "accelerometer") for d in axes if d["accelerometer"]],
                     choice=choice, inflate=float(inflate), warnings=warnings, _handle=handle)

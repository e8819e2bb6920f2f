"""gyrf.imu_params: IMU noise parameters for estimators, from a static record.

The same conventions as the `gyrf imu` command (docs/imu-params.md): per axis
the weighted IEEE 952 fit of the overlapping Allan deviation (octave taus),
Kalibr's continuous-time densities in SI units, the worst axis (or the mean)
in single-valued fields, every value with its 1-sigma (68 %) uncertainty.
"""
import math
from dataclasses import dataclass, field
from typing import List, Optional, Sequence

import numpy as np

_G = 9.80665  # standard gravity, m/s^2 (CGPM 1901)


@dataclass
class AxisParams:
    """One axis: noise density N (u/sqrt(Hz), u = rad/s or m/s^2) and random walk K
    (u/s/sqrt(Hz)) with their sigmas; resolved False: the record does not resolve
    the term and `*_upper` bounds it. bias_instability: the Allan floor / 0.664 (u),
    at bias_instability_tau (s); NaN tau when the curve has no floor (then the
    value is an upper bound)."""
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


@dataclass
class ImuParams:
    """The parameters of a six-axis (or gyro-only) IMU. rate: Hz; choice: "worst"
    or "mean" (what single-valued fields hold); inflate: the factor every written
    value is multiplied by (recorded in each file's comments); topic: Kalibr's
    rostopic."""
    rate: float
    samples: int
    gyro: List[AxisParams]
    accel: List[AxisParams] = field(default_factory=list)
    choice: str = "worst"
    inflate: float = 1.0
    topic: str = "/imu0"

    def _pick(self, axes, attr):
        def value(a):
            if attr == "random_walk" and not a.random_walk_resolved and math.isfinite(a.random_walk_upper):
                return a.random_walk_upper
            return getattr(a, attr)
        if not axes:
            return float("nan"), ""
        if self.choice == "worst":
            worst = max(axes, key=value)
            return value(worst), worst.name
        return sum(value(a) for a in axes) / len(axes), "mean of " + " ".join(a.name for a in axes)

    @property
    def gyroscope_noise_density(self):
        return self._pick(self.gyro, "noise_density")[0] * self.inflate

    @property
    def gyroscope_random_walk(self):
        return self._pick(self.gyro, "random_walk")[0] * self.inflate

    @property
    def accelerometer_noise_density(self):
        return self._pick(self.accel, "noise_density")[0] * self.inflate

    @property
    def accelerometer_random_walk(self):
        return self._pick(self.accel, "random_walk")[0] * self.inflate

    def _header(self, comment="#"):
        lines = [f"{comment} Written by gyrf.imu_params from {self.samples} samples at {self.rate:.6g} Hz; "
                 f"single-valued fields: the {self.choice} axis"]
        if self.inflate != 1.0:
            lines.append(f"{comment} INFLATED: every noise value below is the measured one x {self.inflate:g}, on purpose.")
        return "\n".join(lines) + "\n"

    def _kalibr_fields(self, indent=""):
        out = []
        if self.accel:
            out.append(f"{indent}accelerometer_noise_density: {self.accelerometer_noise_density:.6e}  # m/s^2/sqrt(Hz)")
            out.append(f"{indent}accelerometer_random_walk: {self.accelerometer_random_walk:.6e}  # m/s^3/sqrt(Hz)")
        out.append(f"{indent}gyroscope_noise_density: {self.gyroscope_noise_density:.6e}  # rad/s/sqrt(Hz)")
        out.append(f"{indent}gyroscope_random_walk: {self.gyroscope_random_walk:.6e}  # rad/s^2/sqrt(Hz)")
        out.append(f"{indent}rostopic: {self.topic}")
        return out

    def to_kalibr(self) -> str:
        """Kalibr's imu.yaml (continuous-time densities)."""
        return self._header() + "\n".join(self._kalibr_fields() + [f"update_rate: {self.rate:.6g}"]) + "\n"

    def to_openvins(self) -> str:
        """OpenVINS' kalibr_imu_chain.yaml (OpenCV FileStorage: the %YAML:1.0 line first)."""
        body = ["imu0:", "  T_i_b:"] + [f"    - [{', '.join('1.0' if i == j else '0.0' for j in range(4))}]"
                                         for i in range(4)]
        body += self._kalibr_fields("  ") + ["  time_offset: 0.0", f"  update_rate: {self.rate:.6g}", '  model: "kalibr"']
        return "%YAML:1.0\n" + self._header() + "\n".join(body) + "\n"

    def to_vins(self) -> str:
        """VINS-Mono/Fusion fields: per-sample values, density x sqrt(rate), random walk x sqrt(rate)."""
        r = math.sqrt(self.rate)
        out = []
        if self.accel:
            out += [f"acc_n: {self.accelerometer_noise_density * r:.6e}", f"acc_w: {self.accelerometer_random_walk * r:.6e}"]
        out += [f"gyr_n: {self.gyroscope_noise_density * r:.6e}", f"gyr_w: {self.gyroscope_random_walk * r:.6e}"]
        if self.accel:
            out.append("g_norm: 9.80665")
        return "%YAML:1.0\n" + self._header() + "\n".join(out) + "\n"

    def to_matlab(self) -> str:
        """A MATLAB script building imuSensor from gyroparams/accelparams (per-axis vectors)."""
        def vec(axes, get):
            return "[" + " ".join(f"{get(a) * self.inflate:.6e}" for a in axes) + "]"

        def k(a):
            return a.random_walk if a.random_walk_resolved or not math.isfinite(a.random_walk_upper) else a.random_walk_upper
        text = self._header("%")
        text += (f"gyro = gyroparams('NoiseDensity', {vec(self.gyro, lambda a: a.noise_density)}, "
                 f"'BiasInstability', {vec(self.gyro, lambda a: a.bias_instability)}, 'RandomWalk', {vec(self.gyro, k)});\n")
        if self.accel:
            text += (f"accel = accelparams('NoiseDensity', {vec(self.accel, lambda a: a.noise_density)}, "
                     f"'BiasInstability', {vec(self.accel, lambda a: a.bias_instability)}, "
                     f"'RandomWalk', {vec(self.accel, k)});\n")
            text += f"imu = imuSensor('accel-gyro', 'SampleRate', {self.rate:.6g}, 'Gyroscope', gyro, 'Accelerometer', accel);\n"
        else:
            text += f"imu = imuSensor('accel-gyro', 'SampleRate', {self.rate:.6g}, 'Gyroscope', gyro);\n"
        return text


def _axes(values, names, sensor, rate, allan):
    out = []
    a2 = np.asarray(values, dtype=np.float64)
    if a2.ndim == 1:
        a2 = a2[:, None]
    if a2.ndim != 2:
        raise ValueError(f"{sensor}: an (n,) or (n, axes) array")
    for i in range(a2.shape[1]):
        r = allan(np.ascontiguousarray(a2[:, i]), rate)
        n, n_sd = r.noise["N"]
        k, k_sd = r.noise["K"]
        k_resolved, k_upper = r.noise_bounds["K"]
        bi = r.bias_instability
        out.append(AxisParams(name=names[i] if i < len(names) else f"{sensor[0]}{i}", sensor=sensor,
                              noise_density=n, noise_density_sigma=n_sd, random_walk=k,
                              random_walk_sigma=k_sd if k_resolved else float("nan"),
                              random_walk_resolved=bool(k_resolved), random_walk_upper=k_upper,
                              bias_instability=bi["value"], bias_instability_tau=bi["tau"] if bi["resolved"] else float("nan"),
                              fit_median_rel_error=r.fit["median_rel_error"]))
    return out


def imu_params(t, gyro, accel=None, rate=None, choice="worst", inflate=1.0, topic="/imu0") -> ImuParams:
    """IMU noise parameters of a static record.

    t: time stamps in s (n,), or None with rate given; gyro: (n, 3) or (n,) in
    rad/s (the ROS convention); accel: (n, 3) in m/s^2 or None; rate: Hz, from
    the stamps when None ((n - 1) / (t[-1] - t[0])). choice: "worst" (default)
    or "mean" for single-valued fields; inflate >= 1 multiplies every written
    value (and says so in each file). Returns an ImuParams with .to_kalibr(),
    .to_openvins(), .to_vins(), .to_matlab(). Raises ValueError for bad
    arguments, gyrf.DataError for non-finite samples.
    """
    from . import allan
    if choice not in ("worst", "mean"):
        raise ValueError(f"choice = {choice!r}: 'worst' or 'mean'")
    if not (math.isfinite(inflate) and inflate >= 1.0):
        raise ValueError(f"inflate = {inflate!r}: a finite factor >= 1")
    g = np.asarray(gyro, dtype=np.float64)
    n = g.shape[0]
    if rate is None:
        if t is None:
            raise ValueError("give t (time stamps in s) or rate (Hz)")
        ts = np.asarray(t, dtype=np.float64)
        if ts.shape[0] != n or n < 2 or not np.all(np.isfinite(ts)) or not ts[-1] > ts[0]:
            raise ValueError("t: one finite, increasing stamp per gyro row")
        rate = (n - 1) / (ts[-1] - ts[0])
    rate = float(rate)
    if not (math.isfinite(rate) and rate > 0):
        raise ValueError(f"rate = {rate!r}: a positive sample rate in Hz")
    gyro_axes = _axes(g, ["gx", "gy", "gz"], "gyroscope", rate, allan)
    accel_axes = []
    if accel is not None:
        acc = np.asarray(accel, dtype=np.float64)
        if acc.shape[0] != n:
            raise ValueError(f"accel has {acc.shape[0]} rows, gyro {n}")
        accel_axes = _axes(acc, ["ax", "ay", "az"], "accelerometer", rate, allan)
    return ImuParams(rate=rate, samples=n, gyro=gyro_axes, accel=accel_axes, choice=choice, inflate=float(inflate),
                     topic=topic)

"""gyrf.Monitor: the library's IMU health monitor (gyrf-monitor.h), as
`gyrf monitor` runs it: is this sensor still the one its characterisation
describes? docs/monitor.md has the test and its figures.

    m = gyrf.Monitor("imu_params.json")          # gyrf imu's JSON (path, text or dict)
    windows, events = m.push(t_s, gyro_rad_s)    # any number of samples at a time
    windows[-1]["gyro_x"]["N"]["verdict"]        # "consistent", "degraded", "undecided"
    m.worst                                      # 0 nothing, 1 a term degraded, 2 a fault
"""
import json
import os

import numpy as np

from . import capi

TERMS = ("N", "B", "K")
VERDICTS = ("undecided", "consistent", "degraded")
EVENTS = ("verdict", "stuck", "stuck-end", "saturation", "saturation-end", "bias-step", "time-stopped",
          "time-resumed", "motion", "motion-end")
FAULTS = ((1, "stuck"), (2, "saturated"), (4, "bias-step"), (8, "time-stopped"), (16, "motion"), (32, "gap"))


def fault_words(bits):
    """The window's fault and flag bits as words ("stuck", "motion", ...)."""
    return [w for b, w in FAULTS if bits & b]


class Monitor:
    """A health monitor over the baseline's axes of `sensor` ("gyroscope",
    "accelerometer", or None for every axis). baseline: the path of a gyrf
    imu JSON file, its text, or the parsed dict. rate: the samples' rate in
    Hz (None: the baseline's); the other settings as gyrf-monitor.h's
    gyrf_monitor_config (None: its default). Errors: gyrf.DataError (not
    such a file), ValueError (a setting out of range)."""

    def __init__(self, baseline, sensor="gyroscope", rate=None, false_alarms_per_hour=None, window_s=None,
                 horizon_s=None, random_walk_horizon_s=None, motion_factor=None, tolerance=None):
        if isinstance(baseline, dict):
            text = json.dumps(baseline)
        elif isinstance(baseline, (str, os.PathLike)) and os.path.exists(os.fspath(baseline)):
            with open(os.fspath(baseline)) as f:
                text = f.read()
        else:
            text = str(baseline)
        settings = np.array([0.0 if v is None else float(v) for v in
                             (rate, false_alarms_per_hour, window_s, horizon_s, random_walk_horizon_s,
                              motion_factor, tolerance)])
        self._h = capi.monitor_new(text, sensor or "", settings)
        self.axes = list(capi.monitor_axes(self._h))
        self.worst = 0

    def push(self, t_s, values):
        """Pushes samples: t_s (n,) in seconds, values (n, axes) or (n,) for
        one axis, in the baseline's units (rad/s, m/s^2). Returns (windows,
        events): each completed window as {"t_s": end, axis: {"N": {...},
        "B": {...}, "K": {...}, "faults": [...]}}, each term's verdict,
        estimate with its 95 % interval, factor with its interval,
        decidable_in_s and tau_s; each event as a dict (t_s, axis, kind,
        term, verdict, value)."""
        t = np.ascontiguousarray(t_s, dtype=np.float64).ravel()
        x = np.ascontiguousarray(values, dtype=np.float64)
        if x.ndim == 1:
            x = x.reshape(-1, 1)
        if x.shape != (len(t), len(self.axes)):
            raise ValueError(f"values must be ({len(t)}, {len(self.axes)}): one column per axis {self.axes}")
        raw_windows, raw_events, self.worst = capi.monitor_push(self._h, t, x.ravel())
        windows = []
        for end, reports in raw_windows:
            w = {"t_s": end}
            for name, r in zip(self.axes, reports):
                verdicts, est, low, high, fac, flow, fhigh, dec, tau, faults = r
                w[name] = {"faults": fault_words(faults)}
                for k, term in enumerate(TERMS):
                    w[name][term] = {"verdict": VERDICTS[verdicts[k]], "tau_s": tau[k], "estimate": est[k],
                                     "ci95": (low[k], high[k]), "factor": fac[k], "factor_ci95": (flow[k], fhigh[k]),
                                     "decidable_in_s": dec[k]}
            windows.append(w)
        events = []
        for t_e, axis, kind, term, verdict, value in raw_events:
            e = {"t_s": t_e, "axis": self.axes[axis] if axis >= 0 else "all", "kind": EVENTS[kind]}
            if kind == 0:
                e.update(term=TERMS[term], verdict=VERDICTS[verdict], factor=value)
            elif kind in (3, 5):
                e["value"] = value
            events.append(e)
        return windows, events

"""gyrf.batch: a lot of recordings characterised into one table.

``characterize(paths, client=None, limits=None)`` gives the table of the
``gyrf batch`` command as a pandas DataFrame: one row per unit and axis with
the noise density N, the bias instability, the random walk K (SI units, each
with its 68 % interval), the fit's goodness, the record's length, the verdict
against the limits and the lot's outliers. Column meanings, the limits file
and the outlier rule: docs/fleet.md of libgyrf.

Each unit is one task, :func:`characterize_unit`, which reads its own file
where it runs and returns only its rows: with ``client=None`` the tasks run on
a local thread pool (the reading and the Allan analysis run in C with the GIL
released), with a ``dask.distributed.Client`` on the cluster's workers (the
files must be readable there under the same paths). Limits and lot
statistics are applied afterwards, in the caller, the same way for both.
"""
import json
import math
import os
import warnings
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Dict, List, Optional

import numpy as np

from . import capi

_TERMS = ("noise_density", "bias_instability", "random_walk")

#: The table's columns, in order (those of ``gyrf batch --out FILE.csv``).
COLUMNS = [
    "unit", "file", "status", "reason", "axis", "sensor", "si_unit", "samples", "rate_hz", "hours", "gaps",
    "noise_density", "noise_density_sigma", "noise_density_resolved", "noise_density_upper",
    "bias_instability", "bias_instability_low", "bias_instability_high", "bias_instability_tau",
    "bias_instability_resolved", "b_coefficient", "b_coefficient_sigma", "b_coefficient_resolved", "random_walk",
    "random_walk_sigma", "random_walk_resolved", "random_walk_upper", "fit_median_rel_error", "fit_worst_ratio",
    "fit_chi2_per_dof", "fit_tau_min", "fit_tau_max", "record_long_enough", "hours_for_random_walk_20pct",
    "verdict", "verdict_reason", "outlier", "outlier_terms", "warnings"]


@dataclass
class Options:
    """How each recording is read (the input options of ``gyrf batch``).

    columns: the gyro columns of a text recording (names or 0-based indices;
    default the first numeric one); units: "rad/s" or "deg/s" of those columns
    after ``scale``; accel_columns: accelerometer columns (m/s^2 after
    accel_scale); time_column: seconds, the rate then from the stamps; rate:
    Hz for a recording with neither stamps nor an Fs preamble; topic: a bag's
    IMU topic; field: the gyro vector's field in a vendor message type. A bag gives its gyro (rad/s) and accelerometer (m/s^2)."""
    columns: Optional[List[str]] = None
    units: Optional[str] = None
    scale: float = 1.0
    accel_columns: Optional[List[str]] = None
    accel_scale: float = 1.0
    time_column: Optional[str] = None
    rate: Optional[float] = None
    topic: Optional[str] = None
    field: Optional[str] = None


class UnitError(Exception):
    """A recording that cannot be characterised; the message says why."""


def _unit_name(path):
    """A recording's unit name, as the library names units (gyrf_lot_units)."""
    return capi.lot_units([(path, True)])[0][0][1]


def units_of(paths) -> List[tuple]:
    """The (path, unit name) pairs of a lot, as ``gyrf batch`` finds them (the
    library's walk, gyrf_lot_units): a directory gives every recording below
    it (a ROS 2 bag folder counts as one; hidden entries left out; a symlink
    loop said and not followed), a list file one path per line ('#'
    comments; relative to the list's folder), an iterable of paths each of
    them (a directory walked). Each file once by its real path, in that order;
    what the walk said comes as RuntimeWarnings."""
    single = isinstance(paths, (str, bytes, os.PathLike))
    items = [paths] if single else list(paths)
    found, notes = capi.lot_units([(p, not single) for p in items])
    for line in notes.split("\n"):
        if line:
            warnings.warn(line, RuntimeWarning, stacklevel=2)
    return found


def _is_bag(path):
    """The library's sniffer (gyrf_bag_probe): a bag file by its magic, a ROS 2 bag folder."""
    return capi.bag_probe(path) != capi.GYRF_BAG_NONE


def _read_text(path, o: Options):
    """A text recording through the library's reader (gyrf-recording.h), as
    ``gyrf batch`` reads one: the same rows, the same refusals and messages."""
    def spec(v):
        return ",".join(str(c) for c in v) if v else ""
    rec = capi.read_text(path, spec(o.columns), "" if o.time_column is None else str(o.time_column),
                         spec(o.accel_columns), float(o.scale), float(o.accel_scale), 1)
    notes = [line for line in rec["notes"].split("\n") if line]
    for line in notes:
        warnings.warn(line, RuntimeWarning, stacklevel=3)
    values = rec["values"]
    series = [(name, np.ascontiguousarray(values[:, k]), "m/s^2" if accel else None)
              for k, (name, accel) in enumerate(zip(rec["columns"], rec["accel"]))]
    if rec["quality"] is not None:
        return series, rec["quality"]["rate_hz"], int(rec["quality"]["gaps"]), notes
    rate = o.rate if o.rate is not None else (rec["rate_hz"] or None)
    if rate is None:
        raise UnitError(f"{os.fsdecode(path)}: no sample rate: give rate= (the file has no Fs preamble)")
    return series, rate, 0, notes


def _stamp_grid(t):
    """gyrf.stamp_grid (imported late: the package imports this module)."""
    from . import stamp_grid
    return stamp_grid(t)


def _read_bag(path, o: Options):
    from . import read
    rec = read(path, topic=o.topic, field=o.field)
    # Stamps from the first one, in exact integer ns before the float seconds.
    t = (rec.t_ns - rec.t_ns[0]).astype(np.float64) * 1e-9
    rate = rec.rate  # the library's grid of the bag's stamps (with header.seq), as gyrf's
    if not np.isfinite(rate):
        rate = _stamp_grid(t)["rate_hz"]  # (no grid of the source: the stamps' own fit says why)
    series = [(rec.channels[i], np.ascontiguousarray(rec.gyro[:, i]), rec.units[i]) for i in range(3)]
    if rec.accel is not None:
        series += [(rec.channels[3 + i], np.ascontiguousarray(rec.accel[:, i]), "m/s^2") for i in range(3)]
    return series, rate, int(rec.gaps), rec.notes


def _table_text(text):
    """Text of the table as valid UTF-8, as gyrf batch writes it: a file name's
    bytes that are not UTF-8 become U+FFFD (the DataFrame can then be written
    out as CSV or JSON)."""
    return os.fsencode(text).decode("utf-8", "replace")


def _nan_none(v):
    return None if v is None or (isinstance(v, float) and not math.isfinite(v)) else float(v)


def characterize_unit(path, name=None, options: Optional[Options] = None) -> Dict:
    """One unit: {"status": "ok"|"failed", "rows": [row dict per axis],
    "curves": [{"axis", "sensor", "tau", "dev"}]}. Never raises for a bad
    recording: its failure is one row with the reason. Runs where it is
    called (a thread, or a Dask worker)."""
    from . import Error
    o = options or Options()
    path = os.fsdecode(os.fspath(path))  # bytes too; a name that is not UTF-8 keeps its bytes
    if name is None:  # (a path with a NUL names no file: its row says so under its base name)
        name = _unit_name(path) if "\0" not in path else os.path.basename(path)
    try:
        if "\0" in path:
            raise ValueError(f"{path!r}: a path cannot hold a NUL byte")
        if not os.path.lexists(path):
            raise UnitError(f"{path}: No such file or directory")
        bag = _is_bag(path)
        series, rate, gaps, notes = _read_bag(path, o) if bag else _read_text(path, o)
        # The library's characterisation (gyrf-imu.h), as gyrf batch runs it:
        # no closed loop, seed 0.
        imu = capi.imu_new(capi.GYRF_IMU_WORST, 1.0, 0.0, 0)
        capi.imu_set_record(imu, path, "", float(rate), 0, 0.0, np.zeros(0))
        n = 0
        for axis_name, x, unit in series:
            unit = unit if unit in ("m/s^2", "rad/s") else (o.units or unit)
            if unit not in ("rad/s", "deg/s", "m/s^2"):
                raise UnitError(f"{path}: {axis_name}: unit unknown: give units='deg/s' or 'rad/s'")
            code = {"deg/s": capi.GYRF_IMU_DEG_S, "rad/s": capi.GYRF_IMU_RAD_S, "m/s^2": capi.GYRF_IMU_M_S2}[unit]
            capi.imu_add_axis(imu, axis_name, code, np.ascontiguousarray(x, dtype=np.float64))
            n = x.size
        rows, curves = [], []
        for a in capi.imu_axes(imu):
            nd, rw, b = a["noise_density"], a["random_walk"], a["b_coefficient"]
            accel = a["accelerometer"]
            hours_needed = a["hours_for_random_walk_20pct"]
            rows.append({
                "unit": _table_text(name), "file": _table_text(path), "status": "ok", "reason": "", "axis": _table_text(a["name"]),
                "sensor": "accelerometer" if accel else "gyroscope", "si_unit": "m/s^2" if accel else "rad/s",
                "samples": int(n), "rate_hz": float(rate), "hours": n / rate / 3600.0, "gaps": gaps,
                "noise_density": _nan_none(nd["value"]),
                "noise_density_sigma": _nan_none(nd["sigma"] if nd["resolved"] else None),
                "noise_density_resolved": nd["resolved"], "noise_density_upper": _nan_none(None if nd["resolved"] else nd["upper"]),
                "bias_instability": _nan_none(a["bias_instability"]),
                "bias_instability_low": _nan_none(a["bias_instability_low"]),
                "bias_instability_high": _nan_none(a["bias_instability_high"]),
                "bias_instability_tau": _nan_none(a["bias_instability_tau"]),
                "bias_instability_resolved": a["bias_instability_resolved"],
                "b_coefficient": _nan_none(b["value"]), "b_coefficient_sigma": _nan_none(b["sigma"] if b["resolved"] else None),
                "b_coefficient_resolved": b["resolved"],
                "random_walk": _nan_none(rw["value"]), "random_walk_sigma": _nan_none(rw["sigma"] if rw["resolved"] else None),
                "random_walk_resolved": rw["resolved"], "random_walk_upper": _nan_none(None if rw["resolved"] else rw["upper"]),
                "fit_median_rel_error": _nan_none(a["fit_median_rel_error"]),
                "fit_worst_ratio": _nan_none(a["fit_worst_ratio"]), "fit_chi2_per_dof": _nan_none(a["fit_chi2_per_dof"]),
                "fit_tau_min": _nan_none(a["fit_tau_min"]), "fit_tau_max": _nan_none(a["fit_tau_max"]),
                "record_long_enough": not math.isfinite(hours_needed) and not a["hours_is_lower_bound"],
                "hours_for_random_walk_20pct": _nan_none(hours_needed), "warnings": _table_text("; ".join(notes))})
            curves.append({"axis": a["name"], "sensor": rows[-1]["sensor"], "tau": a["tau"].tolist(),
                           "dev": a["dev"].tolist()})
        return {"status": "ok", "rows": rows, "curves": curves}
    except Exception as e:  # noqa: BLE001 (any failure of one unit is its row, never the lot's end)
        known = isinstance(e, (UnitError, Error, ValueError, OSError, MemoryError))
        reason = str(e) if known else f"internal error: {type(e).__name__}: {e}"
        row = {c: None for c in COLUMNS}
        row.update(unit=_table_text(name), file=_table_text(path), status="failed", reason=_table_text(reason), axis="",
                   sensor="", warnings="")
        return {"status": "failed", "rows": [row], "curves": []}


# --- limits and the lot: the library's (gyrf-lot.h), as gyrf batch's

def _lot(limits):
    """A library lot with `limits` read: a YAML file's path, a mapping (dumped to
    YAML text for the library's reader), or None. Raises ValueError or OSError
    with the library's message, naming the file and the key at fault."""
    lot = capi.lot_new()
    if limits is None:
        return lot
    if isinstance(limits, (str, os.PathLike)):
        capi.lot_read_limits(lot, os.fspath(limits), None)
    elif isinstance(limits, dict):
        import yaml
        capi.lot_read_limits(lot, "limits", yaml.safe_dump(limits))
    else:
        raise ValueError("limits: a YAML file or a mapping (gyroscope:, accelerometer:, min_hours:, k_sigma:)")
    return lot


def _num(v):
    return float("nan") if v is None else float(v)


def _term_numbers(row, term):
    """value, low, high, resolved of a row's term as the lot judges it."""
    v = _num(row.get(term))
    resolved = row.get(term + "_resolved") is True
    if term == "bias_instability":
        lo, hi = _num(row.get("bias_instability_low")), _num(row.get("bias_instability_high"))
    elif resolved:
        s = _num(row.get(term + "_sigma"))
        lo, hi = max(0.0, v - s), v + s
    else:
        lo, hi = 0.0, _num(row.get(term + "_upper"))
    return [v, lo, hi, 1.0 if resolved else 0.0]


def _judged(rows, limits, k, axis_map):
    """A library lot holding rows, judged; and its summary."""
    lot = _lot(limits)
    for name, axis in (axis_map or {}).items():
        capi.lot_map_axis(lot, str(name), "" if axis is None else str(axis))
    for row in rows:
        terms = np.array(sum((_term_numbers(row, t) for t in _TERMS), []), dtype=np.float64)
        capi.lot_add_row(lot, str(row["unit"]), row.get("axis") or "",
                         capi.GYRF_IMU_ACCELEROMETER if row.get("sensor") == "accelerometer" else capi.GYRF_IMU_GYROSCOPE,
                         1 if row["status"] == "ok" else 0, row.get("reason") or "", _num(row.get("hours")), terms)
    return lot, json.loads(capi.lot_judge(lot, 0.0 if k is None else float(k)))


def judge_lot(rows, limits=None, k=None, axis_map=None) -> Dict:
    """Sets each row's verdict, verdict_reason, outlier and outlier_terms by the
    library's lot (gyrf-lot.h: the rules of docs/fleet.md); returns the lot
    summary (k_sigma, groups, outliers), as gyrf batch's FILE.lot.json.
    axis_map: {channel name: "x" | "y" | "z" | None}, which sensor axis a
    channel is in the lot statistics (None: a group of its own); without an
    entry, a name that names its axis (gyro_x, gx_dps) is that axis."""
    lot, summary = _judged(rows, limits, k, axis_map)
    for i, row in enumerate(rows):
        row["verdict"], row["verdict_reason"], row["outlier"], row["outlier_terms"] = capi.lot_row(lot, i)
    return summary


def report(frame, path=None, title=None) -> str:
    """The lot's report page (gyrf_lot_report: one self-contained HTML file, the
    same bytes gyrf batch --report writes for the same lot) from the DataFrame
    :func:`characterize` returns: its rows, judged again by the same limits, k
    and axis map (kept in its attrs), and each unit's curves. Written to path
    when given; returned either way."""
    rows = frame.to_dict("records")
    for row in rows:
        for key, value in row.items():
            if isinstance(value, float) and np.isnan(value) and key not in ("hours",):
                row[key] = None
    lot, _ = _judged(rows, frame.attrs.get("limits"), frame.attrs.get("k"), frame.attrs.get("axis_map"))
    units = []
    for row in rows:
        if row["unit"] not in units:
            units.append(row["unit"])
    curves = frame.attrs.get("curves", {})
    for unit in units:
        for c in curves.get(unit, []):
            capi.lot_add_curve(lot, str(unit), c["axis"],
                               capi.GYRF_IMU_ACCELEROMETER if c["sensor"] == "accelerometer" else capi.GYRF_IMU_GYROSCOPE,
                               np.asarray(c["tau"], dtype=np.float64),
                               np.asarray([np.nan if d is None else d for d in c["dev"]], dtype=np.float64))
    text = capi.lot_report(lot, title)
    if path is not None:
        with open(path, "w", encoding="utf-8", errors="surrogateescape") as f:
            f.write(text)
    return text


def _malloc_trim_threshold():
    # Set without MALLOC_MMAP_THRESHOLD_ (which keeps large buffers on the heap again).
    return bool(os.environ.get("MALLOC_TRIM_THRESHOLD_")) and not os.environ.get("MALLOC_MMAP_THRESHOLD_")


def characterize(paths, client=None, limits=None, k=None, jobs=None, options: Optional[Options] = None,
                 axis_map=None, **option_fields):
    """The lot table as a pandas DataFrame (columns :data:`COLUMNS`, one row per
    unit and axis, a failed unit one row with its reason), in the order of
    :func:`units_of`. Its ``attrs["lot"]`` holds the lot summary and
    ``attrs["curves"]`` each unit's Allan curves (for a lot plot).

    paths: a directory, a list file or an iterable of paths; client: None (a
    thread pool of ``jobs`` threads, default the machine's cores) or a
    dask.distributed.Client; limits: a YAML file or a mapping (docs/fleet.md);
    k: the outlier rule's threshold (None: the limits' k_sigma, else 4); options or option_fields: how to read each file (:class:`Options`);
    axis_map: which sensor axis a channel is in the lot statistics (:func:`judge_lot`).
    """
    import pandas as pd
    o = options or Options(**option_fields)
    units = units_of(paths)
    _lot(limits)  # a bad limits file fails before any unit is read
    if client is None:
        with ThreadPoolExecutor(max_workers=jobs or os.cpu_count() or 1) as pool:
            results = list(pool.map(lambda u: characterize_unit(u[0], u[1], o), units))
    else:
        # Dask's nanny starts its workers with MALLOC_TRIM_THRESHOLD_=65536,
        # which turns glibc's dynamic mmap threshold off: every large buffer
        # is then mapped and unmapped, and parsing a text recording takes
        # about 3x as long (measured; docs/fleet.md says how to start
        # workers without it).
        trimmed = [w for w, v in client.run(_malloc_trim_threshold).items() if v]
        if trimmed:
            warnings.warn(f"{len(trimmed)} Dask worker(s) run with MALLOC_TRIM_THRESHOLD_ set (Dask's default) "
                          "and no MALLOC_MMAP_THRESHOLD_, "
                          "which makes reading text recordings about 3x slower; see docs/fleet.md", RuntimeWarning,
                          stacklevel=2)
        futures = client.map(characterize_unit, [u[0] for u in units], [u[1] for u in units],
                             [o] * len(units), pure=False)
        results = client.gather(futures)
    rows = [r for res in results for r in res["rows"]]
    lot = judge_lot(rows, limits, k, axis_map)
    lot["units"] = len(units)
    lot["failed"] = sum(res["status"] != "ok" for res in results)
    lot["failures"] = [{"unit": r["unit"], "file": r["file"], "reason": r["reason"]} for r in rows
                       if r["status"] != "ok"]
    frame = pd.DataFrame(rows, columns=COLUMNS)
    frame.attrs["lot"] = lot
    frame.attrs["limits"] = os.fspath(limits) if isinstance(limits, os.PathLike) else limits
    frame.attrs["k"] = k
    frame.attrs["axis_map"] = dict(axis_map) if axis_map else None
    frame.attrs["curves"] = {u[1]: res["curves"] for u, res in zip(units, results)}
    return frame

"""gyrf.batch.characterize: the thread pool, a Dask LocalCluster and the CLI agree.

Usage: test_batch.py GYRF FIXTURES (PYTHONPATH: the built gyrf package). TAP on
stdout. Needs pandas and dask.distributed (Debian's python3-pandas,
python3-dask, python3-distributed); skips without them.

A lot of 40 synthetic units (lot_generator.py: closed forms independent of
libgyrf; two deliberate outliers), a real bag fixture written by MCAP's own
writer, an empty file and a file of an unknown format is characterised three
ways: on a local thread pool, on a dask.distributed.LocalCluster of two worker
processes started here and torn down after, and by `gyrf batch`. The two
Python tables must be identical (every cell, exactly); the CLI's table the
same numbers (its CSV read back exactly).
"""
import os
import shutil
import subprocess
import sys
import tempfile

try:
    import numpy as np
    import pandas as pd
    from dask.distributed import Client, LocalCluster
except ImportError as e:
    print(f"1..0 # SKIP {e.name} not installed (apt-get install python3-pandas python3-dask python3-distributed)")
    sys.exit(0)

import gyrf

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "cli"))
import lot_generator as lot  # noqa: E402

count = failed = 0


def check(ok, what):
    global count, failed
    count += 1
    failed += not ok
    print(("ok" if ok else "not ok") + f" {count} - " + " | ".join(str(what).splitlines()))


def main():
    gyrf_exe, fixtures = sys.argv[1], sys.argv[2]
    tmp = tempfile.mkdtemp(prefix="gyrf-pybatch-")
    try:
        root = os.path.join(tmp, "lot")
        os.mkdir(root)
        for i in range(40):
            terms = [dict(lot.TRUTH) for _ in range(3)]
            if i in (5, 17):
                terms[i % 3]["N" if i == 5 else "K"] *= 3.0
            lot.write_csv(os.path.join(root, "unit_%03d.csv" % i), lot.unit(2000 + i, terms))
        shutil.copy(os.path.join(fixtures, "bags", "imu_zstd.mcap"), os.path.join(root, "unit_bag.mcap"))
        open(os.path.join(root, "unit_empty.csv"), "w").close()
        with open(os.path.join(root, "unit_blob.dat"), "wb") as f:
            f.write(bytes(range(256)) * 4)
        opts = dict(units="rad/s", columns=["gx", "gy", "gz"])

        threads = gyrf.batch.characterize(root, jobs=2, **opts)
        check(len(threads) == 40 * 3 + 6 + 2, f"thread pool: {len(threads)} rows (3 per text unit, 6 for the bag, "
                                               "1 per failed unit)")
        failed_rows = threads[threads.status == "failed"]
        check(sorted(failed_rows.unit) == ["unit_blob", "unit_empty"]
              and "unknown format" in failed_rows[failed_rows.unit == "unit_blob"].reason.iloc[0]
              and "empty" in failed_rows[failed_rows.unit == "unit_empty"].reason.iloc[0],
              f"failed units with their reasons: {failed_rows[['unit', 'reason']].values.tolist()}")
        flagged = sorted(set(threads[threads.outlier == True].unit))  # noqa: E712 (a column of bools and None)
        # The bag is another sensor (its gyro_x.. meet the text units' gx.. in
        # one group per sensor axis), its noise far from the lot's: flagged too.
        bag_z = [o["z"] for o in threads.attrs["lot"]["outliers"] if o["unit"] == "unit_bag"]
        check(flagged == ["unit_005", "unit_017", "unit_bag"] and all(abs(z) > 10 for z in bag_z),
              f"outliers flagged: {flagged} (the bag's z: {[round(z, 1) for z in bag_z]})")
        bag = threads[threads.unit == "unit_bag"]
        check(list(bag.sensor) == ["gyroscope"] * 3 + ["accelerometer"] * 3 and abs(bag.rate_hz.iloc[0] - 200) < 1e-3,
              f"the bag: six axes at {bag.rate_hz.iloc[0]:.9g} Hz")
        # The bag's gyro_x and the text units' gx in one group per sensor axis.
        nd = [g for g in threads.attrs["lot"]["groups"] if g["sensor"] == "gyroscope" and g["term"] == "noise_density"]
        check(sorted((g["axis"], tuple(g["channels"])) for g in nd)
              == [("x", ("gx", "gyro_x")), ("y", ("gy", "gyro_y")), ("z", ("gyro_z", "gz"))],
              f"mixed lot: one gyro group per sensor axis: {[(g['axis'], g['count'], g['channels']) for g in nd]}")
        rows = threads.to_dict("records")
        apart = gyrf.batch.judge_lot(rows, axis_map={"gyro_x": None})
        axes = sorted(g["axis"] for g in apart["groups"] if g["sensor"] == "gyroscope" and g["term"] == "noise_density")
        check(axes == ["gyro_x", "x", "y", "z"], f"axis_map gyro_x=None: a group of its own: {axes}")

        # Workers without MALLOC_TRIM_THRESHOLD_ (docs/fleet.md): Dask's default sets it.
        import dask
        with dask.config.set({"distributed.nanny.pre-spawn-environ": {"OMP_NUM_THREADS": 1}}):
            cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
        try:
            with Client(cluster) as client:
                workers = len(client.scheduler_info()["workers"])
                dask = gyrf.batch.characterize(root, client=client, **opts)
        finally:
            cluster.close()
        check(workers == 2, f"LocalCluster with {workers} worker processes")
        try:
            pd.testing.assert_frame_equal(threads, dask, check_exact=True)
            same = True
        except AssertionError as e:
            same = str(e)
        check(same is True, f"Dask table identical to the thread pool's, every cell exactly ({same})")
        check(threads.attrs["lot"] == dask.attrs["lot"], "the same lot summary")

        out = os.path.join(tmp, "cli.csv")
        cli_page = os.path.join(tmp, "cli.html")
        r = subprocess.run([gyrf_exe, "batch", root, "--out", out, "--units", "rad/s", "--column", "gx,gy,gz",
                            "--jobs", "2", "--quiet", "--plot", "none", "--report", cli_page],
                           capture_output=True, text=True)
        check(r.returncode == 2, f"gyrf batch: exit status 2 (two failed units): {r.stderr.strip()[-200:]}")
        cli = pd.read_csv(out, float_precision="round_trip", keep_default_na=False)
        check(list(cli.columns) == gyrf.batch.COLUMNS and list(cli.unit) == list(threads.unit)
              and list(cli.axis.replace("", None).fillna("")) == list(threads.axis.fillna("")),
              "the CLI's table: the same columns, units and axes in the same order")
        worst = 0.0
        exact = True
        for col in ("noise_density", "noise_density_sigma", "bias_instability", "bias_instability_low",
                    "b_coefficient", "random_walk", "random_walk_sigma", "random_walk_upper", "fit_median_rel_error",
                    "fit_chi2_per_dof", "hours", "hours_for_random_walk_20pct"):
            for c, p, unit in zip(cli[col], threads[col], threads.unit):
                c = float(c) if c != "" else float("nan")
                p = float("nan") if p is None else float(p)
                if np.isnan(c) and np.isnan(p):
                    continue
                if unit == "unit_bag":  # the rate from the stamps: the tool's grid fit, numpy's polyfit
                    worst = max(worst, abs(c - p) / max(abs(c), 1e-300))
                elif c != p:
                    exact = False
        check(exact, "text units: every number of the CLI's table equals the Python one exactly")
        check(worst < 1e-9, f"the bag: within {worst:.2g} relative (the rate fitted to the stamps two ways)")
        for col in ("verdict", "outlier_terms", "status"):
            check(list(cli[col].astype(str)) == [str(v) if v is not None else "" for v in threads[col]],
                  f"the CLI's {col} column is the Python one")

        # The report page from the DataFrame is the tool's: the same page with
        # the same numbers (the bag's to the 1e-9 its rate fit allows).
        import re
        page = gyrf.batch.report(threads)
        with open(cli_page, encoding="utf-8") as f:
            tool_page = f.read()
        number = re.compile(r'data-value="([^"]*)"')
        ours, theirs = number.findall(page), number.findall(tool_page)
        same_frame = number.sub("#", page) == number.sub("#", tool_page) and len(ours) == len(theirs)
        worst_page = max((abs(float(a) - float(b)) / max(abs(float(b)), 1e-300) for a, b in zip(ours, theirs)
                          if a != b and "null" not in (a, b)), default=0.0)
        nulls = all((a == "null") == (b == "null") for a, b in zip(ours, theirs))
        check(same_frame and nulls and worst_page < 1e-9,
              f"gyrf.batch.report(frame) is gyrf batch --report's page ({len(ours)} numbers, "
              f"{sum(a != b for a, b in zip(ours, theirs))} differ, worst {worst_page:.2g} relative; "
              f"byte-identical: {page == tool_page})")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"1..{count}")
    return 1 if failed else 0


if __name__ == "__main__":  # the cluster's worker processes import this file
    sys.exit(main())

#!/usr/bin/env python3
"""Coverage of the noise-term intervals of `gyrf allan` over many synthetic seeds.

Usage: noise_coverage.py GYRF SEEDS [TAUS [FIRST_SEED]]   (Debian's python3 with numpy)

Builds the five-term gyro of tests/cli/test-noise-terms.py (closed-form
generators, independent of libgyrf) for SEEDS seeds, fits it with `gyrf allan
--json`, and prints per term the z-score mean and sd, max |z|, and how often
value +- sigma covers the truth (68.3 % expected). Not part of `meson test`:
a study whose figures are quoted in docs/allan.md.
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

from importlib import util as _util  # noqa: E402

spec = _util.spec_from_file_location("nt", os.path.join(os.path.dirname(__file__), "..", "cli", "noise_generator.py"))
nt = _util.module_from_spec(spec)
spec.loader.exec_module(nt)

gyrf, seeds = sys.argv[1], int(sys.argv[2])
first = int(sys.argv[4]) if len(sys.argv) > 4 else 1000
taus = sys.argv[3] if len(sys.argv) > 3 else "octave"
z = {k: [] for k in nt.TRUTH}
with tempfile.TemporaryDirectory() as tmp:
    path = f"{tmp}/gyro.txt"
    for s in range(seeds):
        nt.gyro(first + s).tofile(path, sep="\n", format="%.17g")
        out = subprocess.run([gyrf, "allan", path, "--rate", str(nt.RATE), "--taus", taus, "--json"],
                             capture_output=True, text=True, check=True).stdout
        fit = json.loads(out)["noise"]["fit"]
        for k, truth in nt.TRUTH.items():
            z[k].append((fit[k]["value"] - truth) / fit[k]["sigma"])
for k, v in z.items():
    v = np.array(v)
    print(f"{k}: z mean {v.mean():+.2f} sd {v.std(ddof=1):.2f} max|z| {np.abs(v).max():.2f} "
          f"coverage {100 * np.mean(np.abs(v) <= 1):.1f} % of {len(v)}")

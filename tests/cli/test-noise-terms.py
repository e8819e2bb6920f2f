#!/usr/bin/env python3
"""IEEE 952 noise terms recovered from a synthetic gyro with all five terms known.

Usage: test-noise-terms.py GYRF. TAP on stdout. Needs numpy (Debian's python3-numpy).

The series is built here, independently of libgyrf, from closed forms:
  quantization Q: white angle noise of sd Q differenced, AVAR 3 Q^2 / tau^2
  angle random walk N: white rate of sd N / sqrt(tau0), AVAR N^2 / tau
  bias instability B: flicker rate noise by Kasdin & Walter's fractional
    integration (Proc. IEEE FCS 1992: h_0 = 1, h_k = h_{k-1} (k - 1 + a/2) / k,
    a = 1) of white noise of sd B. Its one-sided PSD is B^2 / (pi f) at low f,
    so AVAR = 2 ln2 h_-1 = (2 ln2 / pi) B^2: exactly IEEE 952's B.
  rate random walk K: cumulative sum of white noise of sd K sqrt(tau0)
  rate ramp R: R t
Each fitted term must lie within 3 of its stated 1-sigma uncertainties. (Over 300
seeds of this recipe, tests/studies/noise_coverage.py: z-score sd 0.89-1.03 per term;
see docs/allan.md.)
"""
import json
import os
import subprocess
import sys
import tempfile

try:
    import numpy as np
except ImportError:
    print("1..0 # SKIP numpy not installed (apt-get install python3-numpy)")
    sys.exit(0)

GYRF = sys.argv[1]
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from noise_generator import N_SAMPLES, RATE, TRUTH, gyro  # noqa: E402


count = 0
failed = 0
with tempfile.TemporaryDirectory() as tmp:
    for seed in (20261213, 20261214, 20261215):
        path = f"{tmp}/gyro.txt"
        gyro(seed).tofile(path, sep="\n", format="%.17g")
        for taus in ("octave", "10"):
            run = subprocess.run([GYRF, "allan", path, "--rate", str(RATE), "--taus", taus, "--json"],
                                 capture_output=True, text=True)
            fit = json.loads(run.stdout)["noise"]["fit"] if run.returncode == 0 else None
            for term, truth in TRUTH.items():
                count += 1
                desc = f"seed {seed}, taus {taus}: {term} = {truth:g} recovered"
                if fit is None:
                    failed += 1
                    print(f"not ok {count} - {desc}\n# exit {run.returncode}: {run.stderr.strip()}")
                    continue
                value, sigma = fit[term]["value"], fit[term]["sigma"]
                z = (value - truth) / sigma if sigma else float("inf")
                line = f"{desc} ({value:.4g} +- {sigma:.2g}, z = {z:+.2f})"
                if abs(z) <= 3.0:
                    print(f"ok {count} - {line}")
                else:
                    failed += 1
                    print(f"not ok {count} - {line}")
print(f"1..{count}")
sys.exit(1 if failed else 0)

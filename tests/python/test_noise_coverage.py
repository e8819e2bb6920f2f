#!/usr/bin/env python3
"""The 68 % intervals of the noise terms cover the truth 68 % of the time.

300 records of the lot generator's five-term gyro (tests/cli/lot_generator.py:
closed-form generators, independent of libgyrf; 2^15 samples at 100 Hz, where
every tau mixes two or three terms), seeds 5000-5299, fitted by gyrf.allan
(octave OADEV, the fit `gyrf allan` prints). For N, B and K: value +- sigma
covers the truth on 62-74 % of the seeds (68.3 % +- 2.5 binomial sd over 300),
and the z-scores of the resolved fits have sd 0.85-1.15. The long five-term
record's figures (2^21 samples, 400 seeds) come from tests/studies/noise_coverage.py
and are in docs/allan.md; that study takes ten minutes, this test seconds.
"""
import os
import sys

try:
    import numpy as np
except ImportError as e:
    print(f"1..0 # SKIP {e.name} not installed (apt-get install python3-numpy)")
    sys.exit(0)

import gyrf

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "cli"))
import lot_generator as lot  # noqa: E402
from noise_generator import five_terms  # noqa: E402

count = failed = 0


def check(ok, what):
    global count, failed
    count += 1
    failed += not ok
    print(("ok" if ok else "not ok") + f" {count} - {what}")


z = {k: [] for k in ("N", "B", "K")}
resolved = {k: [] for k in z}
for seed in range(5000, 5300):
    r = gyrf.allan(five_terms(lot.TRUTH, np.random.default_rng(seed), lot.SAMPLES, lot.RATE), lot.RATE)
    for k in z:
        value, sigma = r.noise[k]
        z[k].append((value - lot.TRUTH[k]) / sigma)
        resolved[k].append(r.noise_bounds[k][0])
for k in z:
    v, ok = np.array(z[k]), np.array(resolved[k])
    coverage = 100 * np.mean(np.abs(v) <= 1)
    check(62 <= coverage <= 74, f"{k}: value +- sigma covers the truth on {coverage:.1f} % of 300 seeds (62-74)")
    sd = v[ok].std(ddof=1)
    check(0.85 <= sd <= 1.15, f"{k}: z sd {sd:.2f} over the {ok.sum()} resolved fits (0.85-1.15)")
# HDEV (non-overlapping Hadamard): its estimates one octave apart are far less
# correlated than OADEV's (0.20 against 0.53 for white FM), and with OADEV's
# correlations in the fit K's intervals covered the truth on 81 % of these seeds.
# N and B still cover 73-75 % (too wide; docs/performance.md, issue notes).
zk = []
for seed in range(5000, 5300):
    r = gyrf.allan(five_terms(lot.TRUTH, np.random.default_rng(seed), lot.SAMPLES, lot.RATE), lot.RATE, stat="hdev")
    value, sigma = r.noise["K"]
    zk.append((value - lot.TRUTH["K"]) / sigma)
coverage = 100 * np.mean(np.abs(np.array(zk)) <= 1)
check(62 <= coverage <= 74, f"hdev K: value +- sigma covers the truth on {coverage:.1f} % of 300 seeds (62-74)")
print(f"1..{count}")
sys.exit(1 if failed else 0)

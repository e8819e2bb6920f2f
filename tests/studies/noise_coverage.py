#!/usr/bin/env python3
"""Coverage of the noise-term intervals over many synthetic seeds.

Usage: noise_coverage.py SEEDS [FIRST_SEED [CONFIG [STAT]]]   (Debian's python3
with numpy; PYTHONPATH=build/bindings/python; STAT a gyrf.allan statistic,
default oadev)

CONFIG "long" (default): the five-term gyro of tests/cli/test-noise-terms.py,
2^21 samples at 100 Hz (noise_generator.gyro, seeds 1000.. in docs/allan.md).
CONFIG "short": the lot generator's terms (tests/cli/lot_generator.py), 2^15
samples, where every tau mixes two or three terms (seeds 5000..). Both are
closed-form generators independent of libgyrf. Each record is fitted by
gyrf.allan (octave taus, the library's default fit, the one `gyrf allan`
prints), and per term it prints the z-score mean and sd, how often the term is
unresolved, and how often value +- sigma covers the truth (68.3 % expected;
an unresolved term reports value 0 with the sd it would have if freed, and
counts as covered when that sd reaches the truth); beside it, the coverage
when an unresolved term counts by its upper bound instead. Not part of
`meson test`: a study whose figures are quoted in docs/allan.md (binomial sd
of a 68 % coverage over n seeds: sqrt(0.68 * 0.32 / n), 2.3 % for 400).
"""
import os
import sys

import numpy as np

import gyrf

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "cli"))
import lot_generator  # noqa: E402
import noise_generator  # noqa: E402

seeds = int(sys.argv[1])
config = sys.argv[3] if len(sys.argv) > 3 else "long"
stat = sys.argv[4] if len(sys.argv) > 4 else "oadev"
if config == "long":
    truth, rate = noise_generator.TRUTH, noise_generator.RATE
    first = int(sys.argv[2]) if len(sys.argv) > 2 else 1000

    def record(seed):
        return noise_generator.gyro(seed)
elif config == "short":
    truth, rate = lot_generator.TRUTH, lot_generator.RATE
    first = int(sys.argv[2]) if len(sys.argv) > 2 else 5000

    def record(seed):
        return noise_generator.five_terms(truth, np.random.default_rng(seed), lot_generator.SAMPLES, rate)
else:
    sys.exit(f"noise_coverage.py: unknown CONFIG {config!r} (long or short)")

z = {k: [] for k in truth}
resolved = {k: [] for k in truth}
bounded = {k: [] for k in truth}  # the truth is under the reported upper bound
for s in range(first, first + seeds):
    r = gyrf.allan(record(s), rate, stat=stat)
    for k, t in truth.items():
        value, sigma = r.noise[k]
        ok, upper = r.noise_bounds[k]
        z[k].append((value - t) / sigma)
        resolved[k].append(ok)
        bounded[k].append(bool(t <= upper) if not ok else abs(value - t) <= sigma)
print(f"{seeds} seeds from {first}, config {config}, {stat}")
for k in truth:
    v, ok = np.array(z[k]), np.array(resolved[k])
    print(f"{k}: z mean {v[ok].mean() if ok.any() else float('nan'):+.2f} sd {v[ok].std(ddof=1) if ok.sum() > 1 else float('nan'):.2f} "
          f"(resolved), unresolved {np.sum(~ok)}, coverage {100 * np.mean(np.abs(v) <= 1):.1f} %, "
          f"with bounds for the unresolved {100 * np.mean(bounded[k]):.1f} %")

#!/usr/bin/env python3
"""Correlation of a statistic's variance estimates one and two octaves apart.

Usage: octave_correlation.py STAT [RECORDS]   (Debian's python3 with numpy;
PYTHONPATH=build/bindings/python; RECORDS default 1000)

For each power-law noise type (white PM as differenced white noise, flicker PM
as differenced 1/f-filtered noise, white FM, flicker FM by a 1/f amplitude
filter in the frequency domain, random-walk FM as summed white noise), RECORDS
records of 2^14 samples, the variance at m = 1, 2, 4, .., 1024 by gyrf.allan,
and the correlation across records of the estimates at m and 2m (and m and
4m), averaged over m = 4..256. Not part of `meson test`: the source of the
TermResponse.octave_correlation tables (src/core/allan/noise_terms.cpp) the
noise-term fit uses as its error model. A correlation estimated from 1000
records has a sd of about (1 - r^2) / sqrt(1000), 0.03.
"""
import sys

import numpy as np

import gyrf

N = 2**14
FACTORS = [1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024]


def generate(kind, rng):
    w = rng.standard_normal(N)
    if kind == "white FM":
        return w
    if kind == "random-walk FM":
        return np.cumsum(w) * 0.01
    if kind == "white PM":
        return np.diff(np.concatenate([[0.0], w]))
    f = np.fft.rfftfreq(2 * N)
    gain = np.zeros_like(f)
    gain[1:] = f[1:] ** -0.5
    flicker = np.fft.irfft(np.fft.rfft(rng.standard_normal(2 * N)) * gain)[:N]
    return flicker if kind == "flicker FM" else np.diff(np.concatenate([[0.0], flicker]))


def main():
    stat = sys.argv[1] if len(sys.argv) > 1 else "oadev"
    records = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    for kind in ["white PM", "flicker PM", "white FM", "flicker FM", "random-walk FM"]:
        v = np.array([gyrf.allan(generate(kind, np.random.default_rng(s)), 1.0, stat=stat, m=FACTORS).dev ** 2
                      for s in range(records)])
        one = [np.corrcoef(v[:, i], v[:, i + 1])[0, 1] for i in range(2, 8)]
        two = [np.corrcoef(v[:, i], v[:, i + 2])[0, 1] for i in range(2, 7)]
        print(f"{stat} {kind:15s} one octave {np.mean(one):.2f}  two octaves {np.mean(two):.2f}")


if __name__ == "__main__":
    main()

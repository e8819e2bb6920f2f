"""A synthetic production lot for the batch tests: each unit a three-axis
gyro with the five IEEE 952 terms at known values (rad/s based), built from
closed forms independent of libgyrf (the recipe of noise_generator.py:
differenced white phase for Q, white rate for N, Kasdin's 1/f filter for B,
summed white for K, a ramp for R), written as the CSV a logger produces."""
import numpy as np

RATE = 100.0
SAMPLES = 1 << 15  # 328 s at 100 Hz per unit
# Terms chosen so that N, B and K each rule a stretch of the curve a short
# record resolves: N to 0.1 s, B from there to 2 s, K beyond.
TRUTH = {"Q": 1e-4, "N": 1e-3, "B": 5e-3, "K": 4e-3, "R": 2e-6}


def flicker(n, sd, rng):
    h = np.empty(n)
    h[0] = 1.0
    k = np.arange(1, n)
    h[1:] = np.cumprod((k - 1 + 0.5) / k)
    m = 1 << int(np.ceil(np.log2(2 * n)))  # zero-padded: linear, not circular, convolution
    return np.fft.irfft(np.fft.rfft(h, m) * np.fft.rfft(sd * rng.standard_normal(n), m), m)[:n]


def axis(terms, rng, n=SAMPLES, rate=RATE):
    tau0 = 1.0 / rate
    y = np.diff(terms["Q"] * rng.standard_normal(n + 1)) / tau0
    y += terms["N"] / np.sqrt(tau0) * rng.standard_normal(n)
    y += flicker(n, terms["B"], rng)
    y += np.cumsum(terms["K"] * np.sqrt(tau0) * rng.standard_normal(n))
    y += terms["R"] * tau0 * np.arange(n)
    return y


def unit(seed, axes_terms, n=SAMPLES, rate=RATE):
    """(n, len(axes_terms)) samples in rad/s; axes_terms: one terms dict per axis."""
    rng = np.random.default_rng(seed)
    return np.column_stack([axis(t, rng, n, rate) + 0.01 * (i + 1) for i, t in enumerate(axes_terms)])


def write_csv(path, data, rate=RATE):
    with open(path, "w") as f:
        f.write("# synthetic gyro, rad/s\nFs,%g\ngx,gy,gz\n" % rate)
        np.savetxt(f, data, fmt="%.9e", delimiter=",")

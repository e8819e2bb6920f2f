"""A synthetic production lot for the batch tests: each unit a three-axis
gyro with the five IEEE 952 terms at known values (rad/s based), built from
closed forms independent of libgyrf (noise_generator.five_terms:
differenced white phase for Q, white rate for N, Kasdin's 1/f filter for B,
summed white for K, a ramp for R), written as the CSV a logger produces."""
import numpy as np

from noise_generator import five_terms

RATE = 100.0
SAMPLES = 1 << 15  # 328 s at 100 Hz per unit
# Terms chosen so that N, B and K each rule a stretch of the curve a short
# record resolves: N to 0.1 s, B from there to 2 s, K beyond.
TRUTH = {"Q": 1e-4, "N": 1e-3, "B": 5e-3, "K": 4e-3, "R": 2e-6}


def unit(seed, axes_terms, n=SAMPLES, rate=RATE):
    """(n, len(axes_terms)) samples in rad/s; axes_terms: one terms dict per axis."""
    rng = np.random.default_rng(seed)
    return np.column_stack([five_terms(t, rng, n, rate) + 0.01 * (i + 1) for i, t in enumerate(axes_terms)])


def write_csv(path, data, rate=RATE):
    with open(path, "w") as f:
        f.write("# synthetic gyro, rad/s\nFs,%g\ngx,gy,gz\n" % rate)
        np.savetxt(f, data, fmt="%.9e", delimiter=",")

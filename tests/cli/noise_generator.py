"""The five-term synthetic gyro of the noise-term tests, from closed forms
(independent of libgyrf); see test-noise-terms.py for the recipe."""
import numpy as np

RATE = 100.0
N_SAMPLES = 1 << 21  # 5.8 h at 100 Hz
TRUTH = {"Q": 2e-3, "N": 1e-2, "B": 5e-3, "K": 3.3e-4, "R": 6e-6}  # deg/s based units


def flicker(n, sd, rng):
    h = np.empty(n)
    h[0] = 1.0
    k = np.arange(1, n)
    h[1:] = np.cumprod((k - 1 + 0.5) / k)
    m = 1 << int(np.ceil(np.log2(2 * n)))  # zero-padded: linear, not circular, convolution
    return np.fft.irfft(np.fft.rfft(h, m) * np.fft.rfft(sd * rng.standard_normal(n), m), m)[:n]


def five_terms(terms, rng, n, rate):
    """n samples of a gyro with the IEEE 952 terms {"Q", "N", "B", "K", "R"}
    (base units of the rate's unit) at rate Hz, drawn from rng."""
    tau0 = 1.0 / rate
    y = np.diff(terms["Q"] * rng.standard_normal(n + 1)) / tau0
    y += terms["N"] / np.sqrt(tau0) * rng.standard_normal(n)
    y += flicker(n, terms["B"], rng)
    y += np.cumsum(terms["K"] * np.sqrt(tau0) * rng.standard_normal(n))
    y += terms["R"] * tau0 * np.arange(n)
    return y


def gyro(seed):
    return five_terms(TRUTH, np.random.default_rng(seed), N_SAMPLES, RATE)

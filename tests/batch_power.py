"""Band power of a record from batches: each batch's periodogram summed over its bins, and the batches' mean with its
standard error (what the time-domain checks against an exact value compare)."""

import math

import numpy as np


def batch_power(signal: np.ndarray, step_s: float, batches: int, f_low: float, f_high: float) -> tuple[float, float]:
    """``(mean, standard error)`` of the power in ``(f_low, f_high]`` [unit^2] over ``batches`` equal batches of
    ``signal`` (each's mean removed; one-sided periodograms)."""
    size = signal.size // batches
    x = signal[: batches * size].reshape(batches, size)
    spectrum = np.abs(np.fft.rfft(x - x.mean(axis=1, keepdims=True), axis=1)) ** 2 * 2 * step_s / size
    bins = np.fft.rfftfreq(size, step_s)
    power = spectrum[:, (bins > f_low) & (bins <= f_high)].sum(axis=1) * (bins[1] - bins[0])
    return float(power.mean()), float(power.std(ddof=1) / math.sqrt(batches))

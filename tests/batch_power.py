"""Band power of a record from batches: each batch's Hann-windowed periodogram summed over its bins, and the batches'
mean with its standard error (what the time-domain checks against an exact value compare).

The window matters above a few tens of Hz: a car's power lies at 1-15 Hz, and a rectangular window's sidelobes
(falling as ``1 / f^2``) leak enough of it into 50-400 Hz to move the seat's power there by 10 % and its 400-1000 Hz
power a thousandfold; Hann's fall as ``1 / f^6``."""

import math

import numpy as np


def batch_power(signal: np.ndarray, step_s: float, batches: int, f_low: float, f_high: float) -> tuple[float, float]:
    """``(mean, standard error)`` of the power in ``(f_low, f_high]`` [unit^2] over ``batches`` equal batches of
    ``signal`` (each's mean removed; one-sided Hann-windowed periodograms, scaled by the window's power)."""
    size = signal.size // batches
    x = signal[: batches * size].reshape(batches, size)
    window = np.hanning(size)
    spectrum = np.abs(np.fft.rfft((x - x.mean(axis=1, keepdims=True)) * window, axis=1)) ** 2
    spectrum *= 2 * step_s / np.sum(window**2)
    bins = np.fft.rfftfreq(size, step_s)
    power = spectrum[:, (bins > f_low) & (bins <= f_high)].sum(axis=1) * (bins[1] - bins[0])
    return float(power.mean()), float(power.std(ddof=1) / math.sqrt(batches))

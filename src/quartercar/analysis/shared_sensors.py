"""A sampled LQG's sensor read by a faster system too (the road-noise canceller's reference): its noise, exactly.

``docs/model.md``, "Shared sensors". The lifted loop (:mod:`.sampled`) gives each sensor's sample ``k`` the noise
``sigma_j nu_k`` (``nu`` unit white). One physical accelerometer makes it: a continuous white noise ``n_j(t)`` of
one-sided density ``q_j^2 = 2 sigma_j^2 T``, anti-aliased to the control Nyquist frequency ``f_c / 2`` before the
LQG samples it (the density at which the continuous LQG and the Kalman filter's design take it). Below ``f_c / 2``
the samples determine that noise (Shannon): it is their band-limited interpolation, whose plant-rate transfer from
``nu`` is ``N sigma_j`` (zero phase, ``N`` plant steps per period). A faster reader sees that part and, above
``f_c / 2``, the remainder, independent of the loop and of the same density.

A reference ``r_i = y_i + n_j`` therefore has, with ``T_b = conj(g_b)`` the plant-rate transfer from ``nu_j`` to
the output ``b`` (``g = H^H u``, the lifted responses) and the time-averaged one-sided convention ``2 h / N``,

.. math:: E[\\overline{N_j} Y_b] = 2 h \\sigma_j \\overline{g_{b, N+j}} \\; (f < f_c / 2), \\quad 0 \\text{ above},

and ``G_rr = G_yy + 2 Re E[conj(N_j) Y_i] + q_j^2`` at every frequency. Two sensors' noises are independent.
A simulation's record of the same noise (:func:`continued_sensor_noise`) is built the same way from the samples
the run's LQG drew: their band-limited interpolation plus an independent remainder above ``f_c / 2``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..errors import InputError
from .sampled import SampledLoop

__all__ = ["shared_sensor_spectra", "sensor_noise_density", "continued_sensor_noise"]


def sensor_noise_density(loop: SampledLoop) -> np.ndarray:
    """Each sensor's noise as one continuous white noise: its one-sided density ``q_j = sigma_j sqrt(2 T)``
    [sensor unit/sqrt(Hz)], ``(n_m,)``."""
    return loop.sensor_noise_rms * np.sqrt(2.0 * loop.steps * loop.step_s)


def shared_sensor_spectra(
    loop: SampledLoop, names: Sequence[str], shared: Mapping[str, int], frequency_hz
) -> np.ndarray:
    """The cross-spectral matrix of the outputs ``names`` in which each output named in ``shared`` is read by the
    sensor of that index and carries its noise (see the module docstring), ``(F, K, K)``: ``G_ij = E[conj(Y_i) Y_j]``
    [unit_i unit_j/Hz], one-sided, the plant-rate record's.

    Raises
    ------
    InputError
        For a decimated record (its kept steps' transfers are not the band-limited noise's).
    """
    f = np.asarray(frequency_hz, dtype=float)
    out = loop.spectral_matrix(names, f)
    if not shared:
        return out
    if loop._taps is not None or loop._folds != 1:
        raise InputError("a shared sensor's noise is analysed in the plant-rate record, not a decimated one")
    N, h = loop.steps, loop.step_s
    g = loop._responses(names, *loop._phases(f))[:, :, N:]  # (K, F, n_m): the responses to the sensors' noise
    below = (f < 0.5 / (N * h))[:, None]
    density2 = sensor_noise_density(loop) ** 2
    cross = np.zeros_like(out)  # cross[:, i, b] = E[conj(N_j) Y_b] for the output i that sensor j reads
    for name, j in shared.items():
        i = list(names).index(name)
        cross[:, i, :] = np.where(below, 2.0 * h * loop.sensor_noise_rms[j] * np.conj(g[:, :, j]).T, 0.0)
        out[:, i, i] += density2[j]
    out += cross + np.conj(np.swapaxes(cross, 1, 2))
    return out


def continued_sensor_noise(
    samples: np.ndarray, steps: int, sample_rate_hz: float, density: float, rng: np.random.Generator, n_samples: int
) -> np.ndarray:
    """The plant-rate record ``(n_samples,)`` at ``sample_rate_hz`` of a sensor's noise whose control-rate samples
    are ``samples`` (one per period of ``steps`` plant steps): their band-limited interpolation
    (:func:`scipy.signal.resample`, the FFT's zero padding, which passes through the samples) plus white noise of
    one-sided ``density`` [unit/sqrt(Hz)] above the control Nyquist frequency, independent of them (the rest of
    the FFT's bins of a fresh white record).
    """
    import scipy.signal

    samples = np.asarray(samples, dtype=float)
    n = samples.size * steps
    low = scipy.signal.resample(samples, n) if steps > 1 else samples.copy()
    white = np.fft.rfft(rng.standard_normal(n) * density * np.sqrt(sample_rate_hz / 2.0))
    white[: samples.size // 2 + 1] = 0.0  # the bins up to f_c / 2: the samples' own
    return (low + np.fft.irfft(white, n))[:n_samples]

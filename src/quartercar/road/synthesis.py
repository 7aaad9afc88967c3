"""Seeded synthesis of ISO 8608 random roads (``docs/model.md``, "Road inputs"): white road velocity with the
low-frequency cut-off, and random-phase harmonic synthesis of the displacement profile. Bit for bit the same
road for the same seed.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, check_finite_number, unknown_name_error
from .record import RoadInput, check_steps, checked_record, from_displacement
from .roughness import REFERENCE_WAVENUMBER, RoadRoughness

__all__ = ["SYNTHESIS_METHODS", "white_velocity_road", "harmonic_road", "synthesize_road", "enveloped"]


# -- time-domain synthesis ------------------------------------------------------------------------
SYNTHESIS_METHODS = ("white-velocity", "harmonic")


def white_velocity_road(roughness: RoadRoughness, n_steps: int, step_s: float, seed: int) -> RoadInput:
    """White road velocity of level ``G_w``, high-passed at ``f_0 = n_min v`` (``roughness.n_min``).

    Parameters
    ----------
    roughness : RoadRoughness
    n_steps : int
        Number of plant steps.
    step_s : float
        Plant step ``h`` [s].
    seed : int
        Seed of :func:`numpy.random.default_rng` (same seed, same road, bit for bit).

    Notes
    -----
    The displacement follows ``z' = -w_0 z + beta W(t)`` with ``w_0 = 2 pi n_min v``,
    ``beta^2 = G_w / 2`` and ``W`` unit white noise, so the velocity PSD is
    ``G_w f^2 / (f^2 + f_0^2)`` (a first-order high-pass on white velocity). It is sampled
    exactly (``z_{j+1} = a z_j + s e_j``, ``a = exp(-w_0 h)``, ``s^2 = beta^2 (1 - a^2) / (2 w_0)``)
    and differenced, ``w_j = (z_{j+1} - z_j) / h``. Holding the difference over the
    step shapes the PSD by ``sinc^2(f h)`` (-0.8 % at 500 Hz for h = 0.1 ms).
    """
    check_steps(n_steps, step_s)
    description = {"method": "white-velocity", "seed": seed, **roughness.to_dict()}
    rng = np.random.default_rng(seed)
    beta2 = roughness.velocity_psd / 2.0
    e = rng.standard_normal(n_steps + 1)
    w0 = roughness.cutoff_rad_s
    if w0 == 0:
        z = np.concatenate([[0.0], np.cumsum(np.sqrt(beta2 * step_s) * e[1:])])
    else:
        a = np.exp(-w0 * step_s)
        s = np.sqrt(beta2 * (1 - a * a) / (2 * w0))
        e[0] *= np.sqrt(beta2 / (2 * w0)) / s  # start in the stationary distribution
        velocity = _ar1_velocity(e, float(a), float(s), step_s)
        return checked_record(enveloped(velocity, roughness, step_s), step_s, description)
    record = from_displacement(z, step_s, description)
    if roughness.envelope is None:
        return record
    return checked_record(enveloped(record.velocity, roughness, step_s), step_s, description)


def enveloped(velocity: np.ndarray, roughness: RoadRoughness, step_s: float) -> np.ndarray:
    """The road velocity record as the tire feels it: filtered by the enveloping's gain ``|H(f / v)|``
    (:class:`~quartercar.road.RoadEnvelope`), zero-phase, over the whole record at once (one real FFT;
    the record is taken as periodic, which touches its first and last milliseconds, inside the transient)."""
    if roughness.envelope is None:
        return velocity
    spectrum = np.fft.rfft(velocity)
    spectrum *= np.sqrt(roughness.envelope_gain2(np.fft.rfftfreq(velocity.size, step_s)))
    return np.fft.irfft(spectrum, velocity.size)


_AR1 = None


def _ar1_velocity(x: np.ndarray, a: float, s: float, step_s: float) -> np.ndarray:
    """``(z_(k+1) - z_k) / h`` of ``z_k = s x_k + a z_(k-1)`` (``z_-1 = 0``), written over ``x``.

    The same operations in the same order as ``np.diff(scipy.signal.lfilter([s], [1, -a], x)) / h``
    (tested equal bit for bit), compiled with numba (cached on disk) so that a run neither imports
    scipy.signal (0.3-0.6 s of start-up) nor makes a displacement or difference array: sample ``k - 1``
    of the result goes where ``x[k - 1]``, already used, was.
    """
    global _AR1
    if _AR1 is None:
        from numba import njit

        @njit(cache=True)
        def ar1_velocity(x, a, s, step_s):
            previous = s * x[0]
            for k in range(1, x.size):
                z = s * x[k] + a * previous
                x[k - 1] = (z - previous) / step_s
                previous = z

        _AR1 = ar1_velocity
    _AR1(x, a, s, step_s)  # x: a C-contiguous float64 array of ours (the generator's draws)
    return x[:-1]


def harmonic_road(
    roughness: RoadRoughness,
    n_steps: int,
    step_s: float,
    seed: int,
    n_max: float | None = None,
    f_max_hz: float = 500.0,
) -> RoadInput:
    """Random-phase harmonic (inverse-FFT) displacement profile of PSD ``G_d(n0) (n/n0)^-2``.

    Parameters
    ----------
    roughness : RoadRoughness
        Its ``n_min`` [cycles/m] is the lowest spatial frequency of the profile.
    n_steps, step_s, seed
        As in :func:`white_velocity_road`.
    n_max : float, optional
        Highest spatial frequency [cycles/m]; default ``1.1 f_max_hz / v`` so that the
        temporal band reaches the analysis limit (``n_max >= 500 / v``).
    f_max_hz : float
        Analysis limit [Hz] used for the default ``n_max``.

    Notes
    -----
    ``z(x) = sum_k sqrt(2 G_d(n_k) dn) cos(2 pi n_k x + phi_k)`` with ``n_k = k / L`` on the
    profile length ``L = v n h`` and uniform random phases; evaluated at ``x_j = v j h`` by
    one inverse real FFT (the profile is periodic in ``L``).
    """
    check_steps(n_steps, step_s)
    v, n_min = roughness.speed_mps, roughness.n_min
    n_max = (
        1.1 * f_max_hz / v if n_max is None else check_finite_number(n_max, "n_max [cycles/m]", strictly_positive=True)
    )
    if n_max * v * step_s >= 0.5:
        raise InputError(
            f"n_max = {n_max:g} cycles/m at {v:g} m/s is {n_max * v:g} Hz, above the plant Nyquist "
            f"frequency {0.5 / step_s:g} Hz; lower n_max or the plant step"
        )
    length = v * n_steps * step_s
    dn = 1.0 / length
    k = np.arange(n_steps // 2 + 1)
    n = k * dn
    band = (n >= n_min) & (n <= n_max) & (k > 0)
    if not np.any(band):
        raise InputError(f"the record ({length:g} m) is too short for the band {n_min:g}-{n_max:g} cycles/m")
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, 2 * np.pi, k.size)
    amplitude = np.zeros(k.size)
    amplitude[band] = np.sqrt(2 * roughness.gd_n0 * (n[band] / REFERENCE_WAVENUMBER) ** -2 * dn)
    amplitude *= np.sqrt(roughness.envelope_gain2(n * v))  # the tire's enveloping, if any
    spectrum = amplitude * np.exp(1j * phase) * (n_steps / 2.0)
    z = np.fft.irfft(spectrum, n_steps)
    z = np.append(z, z[0])  # periodic: the step after the last sample returns to the start
    return from_displacement(z, step_s, {"method": "harmonic", "seed": seed, "n_max": n_max, **roughness.to_dict()})


def synthesize_road(
    method: str, roughness: RoadRoughness, n_steps: int, step_s: float, seed: int, **options
) -> RoadInput:
    """Dispatch to :func:`white_velocity_road` (``"white-velocity"``) or :func:`harmonic_road` (``"harmonic"``)."""
    if method == "white-velocity":
        return white_velocity_road(roughness, n_steps, step_s, seed, **options)
    if method == "harmonic":
        return harmonic_road(roughness, n_steps, step_s, seed, **options)
    raise unknown_name_error("road method", method, SYNTHESIS_METHODS)

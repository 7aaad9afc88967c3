"""What a canceller that must act in time can attain: the causal (Wiener-Hopf) bound of road-noise cancellation
(``docs/model.md``, "At the ear", "The causal bound").

The canceller runs at a rate ``fs`` and must produce its anti-noise ``latency`` before the sound reaches the ear:
its estimate of the target ``d`` (the A-weighted pressure at the ear, the quantity reported) is a causal filter of
the references delayed by ``L = ceil(latency fs)`` samples. With the references' spectral factor ``S_rr = Psi
Psi^H`` (``Psi`` causal with a causal inverse: minimum phase) the innovations ``e = Psi^-1 r`` are white, and the
optimal filter takes from their cross-correlation with the target the lags ``k >= L`` (Wiener 1949; Elliott,
*Signal Processing for Active Control*, 2001, section 3.3). Per frequency its residual is the non-causal one plus
``|G - G_L|^2``, ``G`` the innovations' cross-spectrum with the target and ``G_L`` its lags ``>= L``: never below
the non-causal residual, equal to it when the target's dependence on the references lies ``L`` samples back.

Spectral factorisation:

* one reference: the cepstral method (Elliott, eq. 3.3.26): ``Psi = exp(FFT(fold(IFFT(log S))))``; exact on the
  grid, its error the cepstrum's aliasing, which the grid's length bounds;
* several: Wilson's Newton iteration (Wilson, SIAM J. Appl. Math. 23, 1972), quadratically convergent, on the
  references whitened one by one by their own cepstral factors ``D`` (``S = D S' D^H``, ``Psi = D Psi'``), run
  until ``Psi' Psi'^H`` reproduces ``S'`` to :data:`FACTOR_RTOL` at every frequency or the circle's length limits
  it (references nearly coherent in a narrow band have a factor of long memory: the iteration then settles on the
  grid's fixed point); the error it reaches on ``S`` itself is reported. Each step's per-frequency products and
  inverse are compiled (:mod:`quartercar.acoustics.factor_kernels`).

Conventions: spectra as the rest of quartercar has them, one-sided, ``G_ij = E[conj(X_i) X_j]``, on the grid
``f_k = k fs / N``, ``k = 0 .. N/2``; a real process's spectrum at ``-f`` is the conjugate, and real at 0 and at
``fs / 2`` (a continuous loop's cross-spectrum sampled there is taken as its real part). ``S = G^T`` is the
usual ``E[x x^H]``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError

__all__ = [
    "SpectralFactorError",
    "FACTOR_RTOL",
    "FACTOR_MAX_ERROR",
    "SpectralFactor",
    "cepstral_factor",
    "wilson_factor",
    "spectral_factor",
    "minimum_phase",
    "causal_excess",
    "latency_samples",
]

#: The accuracy Wilson's iteration runs to: ``max_f ||Psi Psi^H - S|| / ||S||``; and the largest error it may stop
#: at (the grid's limit, see :func:`wilson_factor`) before it is an error.
FACTOR_RTOL, FACTOR_MAX_ERROR = 1e-10, 1e-2
_MAX_ITERATIONS, _STALLED = 100, 15
#: The relative change of the error below which the iteration has settled on the grid's limit (a fixed point).
_SETTLED = 1e-6


class SpectralFactorError(InputError):
    """The references' spectra have no factor to the accuracy asked (singular: a noiseless reference that the others
    determine). The non-causal bound, which needs none, still holds."""


@dataclass(frozen=True)
class SpectralFactor:
    """``Psi`` (``(F, K, K)`` on the one-sided grid), minimum phase with ``Psi Psi^H = S``, how it was found and
    ``error``: ``max_f ||Psi Psi^H - S|| / ||S||``."""

    psi: np.ndarray
    method: str
    error: float
    iterations: int = 0

    @functools.cached_property
    def inverse(self) -> np.ndarray:
        """``Psi^-1`` (``(F, K, K)``), found once: every target of these references whitens through it."""
        return np.linalg.inv(self.psi)


def _causal_part(half: np.ndarray, n: int) -> np.ndarray:
    """``[g]_+`` on the one-sided grid: the lags ``1 .. N/2 - 1`` of ``g`` and its zero lag's upper triangle, the
    diagonal halved (so that ``[g]_+ + [g]_+^H = g`` for a Hermitian ``g``)."""
    lags = np.fft.irfft(half, n=n, axis=0)
    lags[n // 2 :] = 0.0
    zero = lags[0]
    lags[0] = np.triu(zero, 1) + np.diag(np.diag(zero)) / 2
    return np.fft.rfft(lags, axis=0)


def cepstral_factor(psd: np.ndarray, n: int) -> np.ndarray:
    """The minimum-phase ``psi`` (``(F,)``) with ``|psi|^2 = psd`` on the one-sided grid of an ``n``-point circle:
    the real cepstrum of ``log psd`` folded onto its causal lags."""
    psd = np.asarray(psd, dtype=float)
    if np.any(~np.isfinite(psd)) or np.any(psd <= 0):
        raise SpectralFactorError("a spectral factor needs a positive, finite spectrum at every frequency of its grid")
    cepstrum = np.fft.irfft(np.log(psd), n=n)
    folded = np.zeros(n)
    folded[0] = cepstrum[0] / 2
    folded[1 : n // 2] = cepstrum[1 : n // 2]
    folded[n // 2] = cepstrum[n // 2] / 2
    return np.exp(np.fft.rfft(folded))


def minimum_phase(magnitude: np.ndarray, n: int) -> np.ndarray:
    """The minimum-phase response with ``magnitude`` (``(F,)``, > 0) on the one-sided grid of an ``n``-point
    circle (the cepstral factor of ``magnitude^2``)."""
    return cepstral_factor(np.asarray(magnitude, dtype=float) ** 2, n)


def _error(psi: np.ndarray, s: np.ndarray) -> float:
    product = psi @ np.conj(np.swapaxes(psi, 1, 2))
    return float(np.max(np.linalg.norm(product - s, axis=(1, 2)) / np.linalg.norm(s, axis=(1, 2))))


def wilson_factor(s: np.ndarray, n: int, rtol: float = FACTOR_RTOL) -> SpectralFactor:
    """Wilson's factor of ``s = E[x x^H]`` (``(F, K, K)``, Hermitian positive definite at every frequency of the
    one-sided grid of an ``n``-point circle): ``psi <- psi [psi^-1 s psi^-H + I]_+``, from the zero lag's Cholesky
    factor, until ``psi psi^H`` meets ``s`` to ``rtol`` or settles (two steps in a row change its error by less
    than ``_SETTLED`` of itself), returning the best step. It stops short of ``rtol`` when the
    factor's memory is longer than the circle (references nearly coherent in a narrow band: the factor's tail wraps
    around); the error it reaches is reported, and falls with each doubling of the circle.

    Raises
    ------
    SpectralFactorError
        For a singular covariance, or an error above :data:`FACTOR_MAX_ERROR` (a reference without noise that
        another one determines).
    """
    zero_lag = np.fft.irfft(s, n=n, axis=0)[0]
    try:
        psi = np.broadcast_to(np.linalg.cholesky(zero_lag).astype(complex), s.shape).copy()
    except np.linalg.LinAlgError:
        raise SpectralFactorError("the references' covariance is singular: give each reference its noise") from None
    from .factor_kernels import advanced, whitened

    s = np.ascontiguousarray(s, dtype=complex)
    g = np.empty_like(s)
    best, best_error, iterations, stalled, previous, steady = psi, math.inf, 0, 0, math.inf, 0
    for iteration in range(1, _MAX_ITERATIONS + 1):
        whitened(psi, s, g)  # psi^-1 s psi^-H + I
        step = np.empty_like(s)
        error = advanced(psi, _causal_part(g, n), s, step)  # step = psi [g]_+, and max_f ||step step^H - s|| / ||s||
        psi = step
        stalled = 0 if error < 0.9 * best_error else stalled + 1
        # a fixed point of the iteration on this grid: two steps in a row that change the error by less than
        # _SETTLED (its first wander changes it by a percent or more a step; its best may be a transient before)
        steady = steady + 1 if abs(error - previous) <= _SETTLED * error else 0
        settled = steady >= 2
        if error < best_error:
            best, best_error, iterations = psi, error, iteration
        if best_error <= rtol or stalled >= _STALLED or settled:
            break  # met, or the grid's limit: settled, or 15 Newton steps without a tenth's gain (it may wander)
        previous = error
    if not best_error <= FACTOR_MAX_ERROR:
        raise SpectralFactorError(
            f"the references' spectral factor reproduces their spectra only to {best_error:.2g} (after {iterations} "
            "Newton steps): a reference without noise that the others determine?"
        )
    return SpectralFactor(best, "Wilson", best_error, iterations)


def spectral_factor(g: np.ndarray, n: int) -> SpectralFactor:
    """The minimum-phase factor of the references' spectra ``g`` (``(F, K, K)``, quartercar's convention
    ``G_ij = E[conj(X_i) X_j]``): cepstral for one reference, Wilson's for several."""
    s = np.swapaxes(g, 1, 2).copy()  # E[x x^H]
    s[[0, -1]] = s[[0, -1]].real  # a real sampled process's spectrum is real at 0 Hz and at the Nyquist frequency
    k = s.shape[-1]
    own = np.stack([cepstral_factor(s[:, i, i].real, n) for i in range(k)], axis=1)  # each reference's factor
    if k == 1:
        psi = own[:, :, None]
        return SpectralFactor(psi, "cepstral", _error(psi, s))
    # Wilson on the references whitened one by one (unit diagonal: the spectra's dynamic range, 1e10 and more
    # between 1 Hz and 4 kHz, no longer slows the Newton steps); a diagonal of minimum-phase factors keeps it so
    whitened = wilson_factor(s / (own[:, :, None] * np.conj(own)[:, None, :]), n)
    psi = own[:, :, None] * whitened.psi
    return SpectralFactor(psi, "Wilson (whitened)", _error(psi, s), whitened.iterations)


def latency_samples(latency_s: float, rate_hz: float) -> int:
    """The canceller's latency in whole samples at its rate, rounded up (a part of a sample is a whole one late)."""
    return int(math.ceil(latency_s * rate_hz - 1e-9))


def causal_excess(factor: SpectralFactor, cross: np.ndarray, n: int, lags: list[int]) -> np.ndarray:
    """``(len(lags), F)``: per latency ``L`` (samples), what the optimal filter that must act ``L`` samples early
    leaves above the non-causal residual at each frequency, ``|G - G_L|^2``, in the target's units.

    ``cross`` (``(F, K)``) is ``E[conj(r_i) d]``, the references' cross-spectra with the target."""
    # the innovations' cross-spectra with the target, E[conj(e) d] = conj(Psi^-1) E[conj(r) d]
    innovations = np.einsum("fij,fj->fi", np.conj(factor.inverse), cross)
    correlation = np.fft.irfft(innovations, n=n, axis=0)  # lag k: the target k samples after the innovations
    unique = sorted(set(lags))
    found = np.empty((len(unique), innovations.shape[0]))
    for row, lag in enumerate(unique):
        kept = correlation.copy()
        kept[: min(lag, n)] = 0.0
        kept[n // 2 :] = 0.0  # negative lags: the future
        found[row] = np.sum(np.abs(np.fft.rfft(kept, axis=0) - innovations) ** 2, axis=1)
    return found[[unique.index(lag) for lag in lags]]

"""The causal bound of road-noise cancellation at the ear of a case (``docs/model.md``, "At the ear", "The causal
bound"): what a canceller at ``[noise] rnc_rate_hz`` that must act ``[noise] latency_s`` before the ear attains.

The canceller minimises the A-weighted pressure at the ear, the quantity reported: its target is the mount force
through the NTF (continued outside its file as a causal system, :mod:`quartercar.acoustics.ntf`) and through the
A-weighting as the causal filter it is (:func:`~quartercar.acoustics.levels.a_weighting_response`), over the
canceller's whole band 0 to ``rate / 2``. The spectra are evaluated on the uniform grid of an ``N``-point circle at
the canceller's rate, ``N`` the power of two that holds :data:`MEMORY_S` of it (the exact methods), or on the Welch
bins (the time method). :func:`quartercar.acoustics.causal.causal_excess` gives, per frequency, what the causal
filter leaves above the non-causal residual; the band values add its sum over the band's bins to the exact
non-causal residual, so the causal bound is never above the non-causal one, and equals it where causality costs
nothing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..acoustics.causal import SpectralFactor, causal_excess, latency_samples, spectral_factor
from ..acoustics.levels import a_weighting_response
from ..acoustics.ntf import NoiseTransfer

__all__ = [
    "LATENCIES_MS",
    "MEMORY_S",
    "MAX_MEMORY_S",
    "FACTOR_TARGET",
    "SPECTRUM_FLOOR",
    "CausalExcess",
    "exact_grid",
    "exact_causal_excess",
    "welch_grid",
    "causal_excess_of",
    "floored_references",
    "references_factor",
]

#: The latencies of the latency table [ms].
LATENCIES_MS = (0.0, 1.0, 2.0, 5.0, 10.0, 20.0)
#: The longest memory [s] the exact grid resolves: the circle's length (its frequency step is 1 / this or finer).
#: The slowest decay in the references' correlation (the body mode, ~0.5 s) is far inside it.
MEMORY_S = 8.0
#: The longest circle several references' factor may take [s], and the accuracy it is doubled for (``max_f ||Psi
#: Psi^H - S|| / ||S||``).
MAX_MEMORY_S, FACTOR_TARGET = 64.0, 1e-5
#: The references' spectrum is floored this far under its peak (relative), for the factor's logarithm: a noiseless
#: reference's zero at 0 Hz (120 dB under its peak: nothing a band value sees).
SPECTRUM_FLOOR = 1e-12


@dataclass(frozen=True)
class CausalExcess:
    """Per latency, what the optimal causal canceller leaves above the non-causal residual at each frequency.

    Attributes
    ----------
    frequency_hz : ndarray
        The grid ``k rate / N`` [Hz], ``k = 0 .. N/2``.
    excess_a : ndarray
        ``(len(latencies_s), F)``: the A-weighted excess [Pa^2/Hz].
    excess_z : ndarray
        The unweighted excess [Pa^2/Hz] of the causal filter that minimises the unweighted residual (the one that
        minimises the A-weighted residual may leave any error where the A-weighting ignores it, below 20 Hz).
    latencies_s : tuple of float
    rate_hz : float
    factor : SpectralFactor
    whole_band_dba : ndarray
        Per latency, the A-weighted reduction [dB] over the canceller's whole band (0 to ``rate / 2``, on the grid):
        what its filter minimises, so non-increasing in the latency by construction (a 0-500 Hz value need not be,
        by a hair, where the loop puts power above 500 Hz).
    """

    frequency_hz: np.ndarray
    excess_a: np.ndarray
    excess_z: np.ndarray
    latencies_s: tuple
    rate_hz: float
    factor: SpectralFactor
    whole_band_dba: np.ndarray

    @property
    def step_hz(self) -> float:
        return float(self.frequency_hz[1] - self.frequency_hz[0])

    def pieces(self, cuts: np.ndarray) -> np.ndarray:
        """``(latencies, pieces, 2)``: the A-weighted and unweighted excess power [Pa^2] on each grid bin summed
        over each piece ``[cuts_i, cuts_(i+1))`` (a bin belongs where its centre lies)."""
        f = self.frequency_hz
        index = np.searchsorted(cuts, f, side="right") - 1
        inside = (index >= 0) & (index < cuts.size - 1)
        out = np.zeros((len(self.latencies_s), cuts.size - 1, 2))
        for column, excess in enumerate((self.excess_a, self.excess_z)):
            for row in range(len(self.latencies_s)):
                np.add.at(out[row, :, column], index[inside], excess[row, inside] * self.step_hz)
        return out

    def to_dict(self) -> dict:
        return {
            "rate_hz": self.rate_hz,
            "grid_points": 2 * (self.frequency_hz.size - 1),
            "grid_step_hz": self.step_hz,
            "factor": self.factor.method,
            "factor_error": self.factor.error,
            "factor_iterations": self.factor.iterations,
        }


def exact_grid(rate_hz: float, memory_s: float = MEMORY_S) -> tuple[np.ndarray, int]:
    """The exact methods' grid at the canceller's rate: ``(f, N)``, ``N`` the power of two >= ``rate x memory_s``."""
    n = 2 ** math.ceil(math.log2(rate_hz * memory_s))
    return np.arange(n // 2 + 1) * (rate_hz / n), n


def exact_causal_excess(spectra, references: int, ntf: NoiseTransfer, rate_hz: float, latencies_s) -> CausalExcess:
    """:func:`causal_excess_of` on the exact grid, ``spectra(f) -> (F, K + 1, K + 1)`` (the references' noise in
    it). Several references' factor (Wilson's) is exact only when its memory fits the circle: the circle doubles,
    from :data:`MEMORY_S` up to :data:`MAX_MEMORY_S`, until it reproduces the spectra to :data:`FACTOR_TARGET`
    (nearly coherent references have a factor of long memory: 2 x 10^-6 apart at wheel hop, wheel and body
    accelerometers need 32 s)."""
    memory = MEMORY_S
    while True:
        f, n = exact_grid(rate_hz, memory)
        excess = causal_excess_of(spectra(f), references, ntf, f, n, rate_hz, latencies_s)
        if references == 1 or excess.factor.error <= FACTOR_TARGET or memory >= MAX_MEMORY_S:
            return excess
        memory *= 2


def welch_grid(f: np.ndarray, rate_hz: float) -> tuple[np.ndarray, int, float] | None:
    """The Welch bins ``f`` as the canceller's grid, ``(f up to rate / 2, N, rate)``: the ``N`` (even) whose
    ``N x bin step`` is nearest the rate asked (within a bin's width; that rate is the canceller's); None when the
    bins do not reach its half (the simulation's own rate is lower)."""
    step = float(f[1] - f[0])
    n = 2 * int(round(rate_hz / (2 * step)))
    if n < 4 or f.size < n // 2 + 1:
        return None
    return f[: n // 2 + 1], n, n * step


def causal_excess_of(
    matrix: np.ndarray,
    references: int,
    ntf: NoiseTransfer | None,
    f: np.ndarray,
    n: int,
    rate_hz: float,
    latencies_s,
    factor: SpectralFactor | None = None,
) -> CausalExcess:
    """The causal excess of the references (``matrix[:, :references, :references]``, their noise in it) against the
    target, the last signal of ``matrix`` (the mount force) through ``ntf`` (None: the last signal is the pressure
    itself) and the A-weighting, on the grid ``f`` of an ``n``-point circle at ``rate_hz``, for each of
    ``latencies_s``. ``factor``: the references' spectral factor (:func:`references_factor`), when known."""
    refs = floored_references(matrix, references)
    factor = spectral_factor(refs, n) if factor is None else factor
    lags = [latency_samples(latency, rate_hz) for latency in latencies_s]
    transfer = ntf(f) if ntf is not None else np.ones(f.size)
    path = transfer[:, None] * matrix[:, :references, -1]  # E[conj(r_i) p], p = NTF F: the unweighted target
    weight = a_weighting_response(f)
    cross_a = weight[:, None] * path  # d = A p
    excess_a = causal_excess(factor, cross_a, n, lags)
    excess_z = causal_excess(factor, path, n, lags)
    target_a = np.abs(weight * transfer) ** 2 * matrix[:, -1, -1].real
    captured = np.einsum("fi,fi->f", np.conj(cross_a), np.linalg.solve(refs, cross_a[:, :, None])[:, :, 0]).real
    total = _on_circle(target_a)
    whole = np.array([10 * np.log10(total / _on_circle(target_a - captured + row)) for row in excess_a])
    return CausalExcess(f, excess_a, excess_z, tuple(latencies_s), rate_hz, factor, whole)


def floored_references(matrix: np.ndarray, references: int) -> np.ndarray:
    """The references' block of ``matrix`` with :data:`SPECTRUM_FLOOR` under its peak on the diagonal."""
    refs = matrix[:, :references, :references].copy()
    peak = float(np.max(np.einsum("fii->f", refs).real))
    refs[:, np.arange(references), np.arange(references)] += SPECTRUM_FLOOR * peak
    return refs


def references_factor(matrix: np.ndarray, references: int, n: int) -> SpectralFactor:
    """The spectral factor of the (floored) references of ``matrix`` on an ``n``-point circle, to share between
    targets."""
    return spectral_factor(floored_references(matrix, references), n)


def _on_circle(half: np.ndarray) -> float:
    """The sum over the whole circle of a spectrum on its one-sided grid (the end bins once, the others twice)."""
    return float(half[0] + 2 * half[1:-1].sum() + half[-1])

"""Cross-spectral matrices of the continuous loop on the random road: several outputs at once, with their phase
(``docs/model.md``, "At the ear"). The sampled loop's: :meth:`~quartercar.analysis.sampled.SampledLoop.spectral_matrix`.

For independent white inputs (the road velocity of one-sided PSD ``G_w``, shaped by its high-pass and the tire's
enveloping; the LQG's sensor noise) the one-sided cross-spectral matrix of the outputs is
``G(f) = sum_inputs G_input conj(h(f)) h(f)^T`` with ``h`` the column of transfers from that input; its diagonal is
the outputs' PSDs.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..model.statespace import LinearSystem, Model, as_linear_system
from ..road.roughness import RoadRoughness

__all__ = ["continuous_spectral_matrix", "continuous_spectra"]

#: Eigenvector condition number above which the transfers are solved per frequency instead of by modes.
_MAX_CONDITION = 1e8


def _transfers(system: LinearSystem, names: list[str]):
    """``h(f) -> (F, K)`` of a system's outputs ``names``: by its modes (one eigen-decomposition), or by a solve per
    frequency when the eigenvectors are ill-conditioned."""
    chosen = system.select(names)
    values, vectors = np.linalg.eig(chosen.A)
    if np.linalg.cond(vectors) < _MAX_CONDITION:
        left, right = chosen.C @ vectors, np.linalg.solve(vectors, chosen.B)

        def modal(f: np.ndarray) -> np.ndarray:
            s = 2j * np.pi * f
            return (right[None, :] / (s[:, None] - values[None, :])) @ left.T + chosen.D[None, :]

        return modal
    from .frequency import frequency_response

    def solved(f: np.ndarray) -> np.ndarray:
        response = frequency_response(chosen, f).response
        return np.stack([response[name] for name in names], axis=1)

    return solved


def continuous_spectra(system: LinearSystem | Model, road: RoadRoughness, outputs: Sequence[str], noise=()):
    """``spectra(f) -> (F, K, K)``: :func:`continuous_spectral_matrix` with every input's modes found once.

    Raises
    ------
    InputError
        For an unstable loop (naming its unstable poles).
    """
    from .bands import check_stable, with_road_shape

    check_stable(system)  # an unstable loop has no stationary spectrum: an error, never numbers
    names = list(outputs)
    sources = [(with_road_shape(system, road), None), *noise]
    transfers = [(_transfers(as_linear_system(s, "spectral matrix"), names), level) for s, level in sources]

    def spectra(frequency_hz) -> np.ndarray:
        f = np.asarray(frequency_hz, dtype=float)
        out = np.zeros((f.size, len(names), len(names)), dtype=complex)
        for transfer, level in transfers:
            weight = road.velocity_psd * road.envelope_gain2(f) if level is None else np.full(f.size, level)
            h = transfer(f)
            out += weight[:, None, None] * np.conj(h)[:, :, None] * h[:, None, :]
        return out

    return spectra


def continuous_spectral_matrix(
    system: LinearSystem | Model, road: RoadRoughness, frequency_hz, outputs: Sequence[str], noise=()
) -> np.ndarray:
    """``G_ij(f) = E[conj(Y_i) Y_j]`` [unit_i unit_j/Hz] of ``outputs`` of a stable continuous loop, ``(F, K, K)``.

    Parameters
    ----------
    system : LinearSystem
        From road velocity to (at least) ``outputs``.
    road : RoadRoughness
        Level, speed, high-pass and enveloping of the road.
    frequency_hz : array_like
    outputs : sequence of str
    noise : sequence of (LinearSystem, float)
        Further independent white inputs and their one-sided PSDs (as :meth:`~quartercar.Case.continuous`).

    Examples
    --------
    >>> from quartercar import Case
    >>> case = Case("lfm")
    >>> m = continuous_spectral_matrix(case.system(), case.roughness, [1.0], ["body_acc", "wheel_acc"])
    >>> bool(abs(abs(m[0, 0, 1]) ** 2 / (m[0, 0, 0] * m[0, 1, 1]).real - 1) < 1e-12)  # one input: coherent
    True
    """
    return continuous_spectra(system, road, outputs, noise)(frequency_hz)

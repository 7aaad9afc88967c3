"""What road-noise cancellation can cancel: the multiple coherence of references with a target, and the attainable
attenuation (``docs/model.md``, "At the ear").

An optimal (Wiener) feedforward filter from references ``r`` to a target ``p`` leaves the part of ``p`` that is not
coherent with them (Bendat & Piersol; Oh et al. 2002): the residual PSD is ``G_pp (1 - gamma^2)`` with the multiple
coherence ``gamma^2 = G_pr G_rr^-1 G_rp / G_pp``, so the attainable attenuation is ``-10 log10(1 - gamma^2)`` dB.
One reference with independent additive noise of SNR ``s`` (at that frequency) has ``gamma^2 = s / (1 + s)``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["multiple_coherence", "attainable_attenuation_db"]


def multiple_coherence(matrix: np.ndarray, references: int) -> np.ndarray:
    """``gamma^2(f)`` of the last signal of a cross-spectral matrix ``(F, K, K)`` with its first ``references``.

    ``matrix`` holds ``G_ij = E[conj(X_i) X_j]`` (the references first, the target last); a singular ``G_rr`` (two
    noiseless references driven by one input) is handled by its pseudo-inverse. Where the target has no power the
    coherence is 0. Clipped to ``[0, 1]`` (rounding).
    """
    m = np.asarray(matrix)
    k = int(references)
    g_rr, g_rp, g_pp = m[:, :k, :k], m[:, :k, -1], m[:, -1, -1].real
    scale = np.sqrt(np.maximum(np.einsum("fii->fi", g_rr).real, 0.0))  # normalise: the pseudo-inverse is scale-free
    safe = np.where(scale > 0, scale, 1.0)
    normal = g_rr / (safe[:, :, None] * safe[:, None, :])
    explained = np.einsum(
        "fi,fij,fj->f", np.conj(g_rp / safe), np.linalg.pinv(normal, rcond=1e-12, hermitian=True), g_rp / safe
    ).real
    with np.errstate(invalid="ignore", divide="ignore"):
        gamma2 = np.where(g_pp > 0, explained / np.where(g_pp > 0, g_pp, 1.0), 0.0)
    return np.clip(gamma2, 0.0, 1.0)


def attainable_attenuation_db(gamma2) -> np.ndarray:
    """``-10 log10(1 - gamma^2)`` [dB] (``inf`` where the coherence is 1)."""
    with np.errstate(divide="ignore"):
        return -10.0 * np.log10(1.0 - np.asarray(gamma2, dtype=float))

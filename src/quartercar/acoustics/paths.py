"""A seat's pressure as the sum of its paths, which path makes it (transfer path analysis), and what a set of
references leaves of it (``docs/model.md``, "The ear in the car").

One convention throughout, quartercar's: one-sided spectra ``G_ij = E[conj(X_i) X_j]``. With the pressure at seat
``s`` the sum of the mounts' forces through their paths, ``p_s = sum_m h_sm F_m``:

* its PSD is ``G_pp = sum_mn conj(h_sm) G_mn h_sn = h^H G_FF h``;
* its cross-spectrum with a reference ``r`` is ``E[conj(r) p_s] = sum_m G_rm h_sm``;
* path ``m``'s partial contribution is ``|h_sm|^2 G_mm``; their sum is the incoherent sum, which the coherent
  ``G_pp`` exceeds where the corners' forces add in phase at the seat and falls short of where they cancel;
* a reference set ``R`` leaves the Wiener residual ``G_pp - g^H G_RR^-1 g``, ``g = E[conj(r_R) p_s]``, whose ratio
  to ``G_pp`` is one less the multiple coherence (Bendat & Piersol, *Random Data*, 2010, section 7.3).

numpy only.
"""

from __future__ import annotations

import numpy as np

__all__ = ["seat_psd", "path_psd", "seat_cross", "residual_psd", "seat_matrix"]


def seat_psd(g_ff: np.ndarray, h: np.ndarray) -> np.ndarray:
    """``(F, S)``: each seat's pressure PSD ``h^H G_FF h`` from the mounts' forces ``g_ff`` (``(F, M, M)``) and the
    paths ``h`` (``(F, S, M)``)."""
    return np.einsum("fsm,fmn,fsn->fs", np.conj(h), g_ff, h).real


def path_psd(g_ff: np.ndarray, h: np.ndarray) -> np.ndarray:
    """``(F, S, M)``: each path's partial contribution ``|h_sm|^2 G_mm``."""
    return np.abs(h) ** 2 * np.einsum("fmm->fm", g_ff).real[:, None, :]


def seat_cross(g_rf: np.ndarray, h: np.ndarray) -> np.ndarray:
    """``(F, R, S)``: the references' cross-spectra with each seat's pressure, ``E[conj(r) p_s] = sum_m G_rm h_sm``,
    from ``g_rf`` (``(F, R, M)``, ``E[conj(r) F_m]``)."""
    return np.einsum("frm,fsm->frs", g_rf, h)


def residual_psd(g_rr: np.ndarray, g_rp: np.ndarray, g_pp: np.ndarray, subsets: np.ndarray) -> np.ndarray:
    """``(F, C)``: what the optimal (non-causal) filter from each subset of the references leaves of one target;
    ``(F, C, T)`` of ``T`` targets at once (each subset's block solved once for all).

    ``g_rr`` (``(F, R, R)``, the references' noise in it, so that every subset's block is regular), ``g_rp``
    (``(F, R)`` or ``(F, R, T)``, ``E[conj(r) p]``), ``g_pp`` (``(F,)`` or ``(F, T)``) and ``subsets`` (``(C, n)``
    reference indices). Floored at zero (rounding)."""
    subsets = np.asarray(subsets, dtype=int)
    one = g_rp.ndim == 2
    targets = g_rp[:, :, None] if one else g_rp
    block = g_rr[:, subsets[:, :, None], subsets[:, None, :]]  # (F, C, n, n)
    cross = targets[:, subsets]  # (F, C, n, T)
    explained = np.einsum("fcnt,fcnt->fct", np.conj(cross), np.linalg.solve(block, cross)).real
    left = np.maximum(np.reshape(g_pp, (g_pp.shape[0], 1, -1)) - explained, 0.0)
    return left[..., 0] if one else left


def seat_matrix(g_rr: np.ndarray, g_rp: np.ndarray, g_pp: np.ndarray) -> np.ndarray:
    """``(F, R + 1, R + 1)``: the references and one seat's pressure as one cross-spectral matrix, the pressure
    last (the form :func:`quartercar.studies.rnc.causal_excess_of` takes)."""
    count = g_rr.shape[-1]
    out = np.empty((g_rr.shape[0], count + 1, count + 1), dtype=complex)
    out[:, :count, :count] = g_rr
    out[:, :count, -1] = g_rp
    out[:, -1, :count] = np.conj(g_rp)
    out[:, -1, -1] = g_pp
    return out

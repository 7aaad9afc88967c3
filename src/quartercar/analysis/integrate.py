"""Adaptive Gauss-Kronrod integration of several smooth integrands at once, evaluated in batches.

Why written here: :func:`scipy.integrate.quad_vec` calls the integrand one abscissa at a time, while the
sampled-data spectra (:mod:`quartercar.analysis.sampled`) cost little per frequency only when thousands are
evaluated together. Here every panel that needs work is evaluated in one call, with the 7-point Gauss and
15-point Kronrod rules on the same nodes; a panel whose two rules disagree by more than its share of the
tolerance is halved. Breakpoints (the spectral peaks) seed the panels.
"""

from __future__ import annotations

import numpy as np

__all__ = ["integrate"]

# Kronrod 15 nodes on [-1, 1] and the weights of K15 and of the embedded Gauss 7 rule.
_X = np.array(
    [
        -0.991455371120812639206854697526329,
        -0.949107912342758524526189684047851,
        -0.864864423359769072789712788640926,
        -0.741531185599394439863864773280788,
        -0.586087235467691130294144845693013,
        -0.405845151377397166906606412076961,
        -0.207784955007898467600689403773245,
        0.0,
        0.207784955007898467600689403773245,
        0.405845151377397166906606412076961,
        0.586087235467691130294144845693013,
        0.741531185599394439863864773280788,
        0.864864423359769072789712788640926,
        0.949107912342758524526189684047851,
        0.991455371120812639206854697526329,
    ]
)
_WK = np.array(
    [
        0.022935322010529224963732008058970,
        0.063092092629978553290700663189204,
        0.104790010322250183839876322541518,
        0.140653259715525918745189590510238,
        0.169004726639267902826583426598550,
        0.190350578064785409913256402421014,
        0.204432940075298892414161999234649,
        0.209482141084727828012999174891714,
        0.204432940075298892414161999234649,
        0.190350578064785409913256402421014,
        0.169004726639267902826583426598550,
        0.140653259715525918745189590510238,
        0.104790010322250183839876322541518,
        0.063092092629978553290700663189204,
        0.022935322010529224963732008058970,
    ]
)
_WG = np.zeros(15)
_WG[1::2] = [
    0.129484966168869693270611432679082,
    0.279705391489276667901467771423780,
    0.381830050505118944950369775488975,
    0.417959183673469387755102040816327,
    0.381830050505118944950369775488975,
    0.279705391489276667901467771423780,
    0.129484966168869693270611432679082,
]


def _panels(function, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(Kronrod values (P, K), error estimates (P, K))`` of the panels ``[lo, hi]``, evaluated in one call."""
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    x = (mid[:, None] + half[:, None] * _X[None, :]).ravel()
    y = np.asarray(function(x), dtype=float).reshape(lo.size, 15, -1)
    kronrod = np.einsum("pnk,n->pk", y, _WK) * half[:, None]
    gauss = np.einsum("pnk,n->pk", y, _WG) * half[:, None]
    return kronrod, np.abs(kronrod - gauss)


def integrate(function, a: float, b: float, breakpoints=(), rtol: float = 1e-10, max_rounds: int = 60):
    """``int_a^b function(x) dx`` for a vector-valued ``function`` of an array of abscissae.

    Parameters
    ----------
    function : callable
        ``function(x)`` with ``x`` of shape ``(F,)`` returns shape ``(F, K)``: ``K`` integrands at once.
    a, b : float
        The interval, ``a < b``.
    breakpoints : array_like
        Points where the integrands change fast (peaks): panels start there (those outside ``[a, b]`` are
        ignored).
    rtol : float
        Relative tolerance of each integral: the summed error estimates of integral ``k`` must fall below
        ``rtol`` times its value (or ``rtol`` times the largest integral, for one that is nearly 0).
    max_rounds : int
        Halving rounds at most.

    Returns
    -------
    ndarray, shape (K,)
        The integrals.

    Raises
    ------
    RuntimeError
        When the rounds run out before the tolerance is met (a bug or a pathological integrand).
    """
    edges = np.unique(np.concatenate([[a, b], np.asarray(breakpoints, dtype=float)]))
    edges = edges[(edges >= a) & (edges <= b)]
    lo, hi = edges[:-1], edges[1:]
    value, error = _panels(function, lo, hi)
    for _ in range(max_rounds):
        total = value.sum(axis=0)
        allowed = rtol * np.maximum(np.abs(total), 1e-6 * np.abs(total).max(initial=0.0))
        excess = error.sum(axis=0) > allowed
        if not excess.any():
            return total
        # halve the panels whose error, in an integral still above its tolerance, exceeds an even share of it
        share = (error / np.where(allowed > 0, allowed, np.inf))[:, excess]
        split = share.max(axis=1) > 1.0 / lo.size
        if not split.any():
            split = share.max(axis=1) >= share.max()
        mid = 0.5 * (lo[split] + hi[split])
        new_lo, new_hi = np.concatenate([lo[split], mid]), np.concatenate([mid, hi[split]])
        new_value, new_error = _panels(function, new_lo, new_hi)
        keep = ~split
        lo, hi = np.concatenate([lo[keep], new_lo]), np.concatenate([hi[keep], new_hi])
        value, error = np.vstack([value[keep], new_value]), np.vstack([error[keep], new_error])
    raise RuntimeError(f"the integral did not converge to {rtol:g} in {max_rounds} rounds ({lo.size} panels)")

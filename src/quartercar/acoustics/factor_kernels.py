"""The compiled per-frequency steps of Wilson's spectral factorisation (numba; imported by
:func:`quartercar.acoustics.causal.wilson_factor` only).

Each Newton step is, at every frequency of the grid, a few products and an inverse of ``K x K`` complex matrices,
around one FFT pair (numpy's). numpy's stacked linear algebra makes one pass over the grid per operation, each with
its own temporaries (an inverse, three products, a norm: 30 ms a step on 16 385 frequencies of three references);
these kernels fuse them into one pass per half of the step, with no allocation per frequency, and release the GIL
(the car's factors are found two at a time in threads).

Every kernel is defined at module level, so that numba's on-disk cache hits in a new process (see
:mod:`quartercar.engine.kernels`).
"""

import numpy as np
from numba import njit


@njit(cache=True, nogil=True, error_model="numpy")
def _invert(a, out, work):
    """``out = a^-1`` (``K x K`` complex) by Gauss-Jordan elimination with partial pivoting; ``work``: ``K x K``."""
    k = a.shape[0]
    for i in range(k):
        for j in range(k):
            work[i, j] = a[i, j]
            out[i, j] = 1.0 if i == j else 0.0
    for c in range(k):
        pivot, size = c, work[c, c].real ** 2 + work[c, c].imag ** 2
        for r in range(c + 1, k):
            candidate = work[r, c].real ** 2 + work[r, c].imag ** 2
            if candidate > size:
                pivot, size = r, candidate
        if size == 0.0:  # singular: no inverse (numba raises on a complex division by zero)
            out[:, :] = np.nan
            return
        if pivot != c:
            for j in range(k):
                work[c, j], work[pivot, j] = work[pivot, j], work[c, j]
                out[c, j], out[pivot, j] = out[pivot, j], out[c, j]
        scale = 1.0 / work[c, c]
        for j in range(k):
            work[c, j] *= scale
            out[c, j] *= scale
        for r in range(k):
            if r != c:
                m = work[r, c]
                if m != 0:
                    for j in range(k):
                        work[r, j] -= m * work[c, j]
                        out[r, j] -= m * out[c, j]


@njit(cache=True, nogil=True, error_model="numpy")
def whitened(psi, s, g):
    """``g = psi^-1 s psi^-H + I`` at every frequency (``(F, K, K)`` each), in place in ``g``."""
    count, k = psi.shape[0], psi.shape[1]
    inverse = np.empty((k, k), dtype=np.complex128)
    work = np.empty((k, k), dtype=np.complex128)
    left = np.empty((k, k), dtype=np.complex128)
    for f in range(count):
        _invert(psi[f], inverse, work)
        for i in range(k):  # left = psi^-1 s
            for j in range(k):
                acc = 0j
                for m in range(k):
                    acc += inverse[i, m] * s[f, m, j]
                left[i, j] = acc
        for i in range(k):  # g = left psi^-H + I, Hermitian: its upper triangle, mirrored
            for j in range(i, k):
                acc = 1.0 + 0j if i == j else 0j
                for m in range(k):
                    acc += left[i, m] * np.conj(inverse[j, m])
                if i == j:
                    g[f, i, i] = acc.real
                else:
                    g[f, i, j] = acc
                    g[f, j, i] = np.conj(acc)


@njit(cache=True, nogil=True, error_model="numpy")
def advanced(psi, plus, s, out):
    """``out = psi plus`` at every frequency, and the step's error ``max_f ||out out^H - s||_F / ||s||_F``."""
    count, k = psi.shape[0], psi.shape[1]
    worst = 0.0
    for f in range(count):
        for i in range(k):
            for j in range(k):
                acc = 0j
                for m in range(k):
                    acc += psi[f, i, m] * plus[f, m, j]
                out[f, i, j] = acc
        miss, size = 0.0, 0.0
        for i in range(k):  # both Hermitian: the upper triangle, off the diagonal twice
            for j in range(i, k):
                acc = 0j
                for m in range(k):
                    acc += out[f, i, m] * np.conj(out[f, j, m])
                d = acc - s[f, i, j]
                twice = 1.0 if i == j else 2.0
                miss += twice * (d.real * d.real + d.imag * d.imag)
                size += twice * (s[f, i, j].real * s[f, i, j].real + s[f, i, j].imag * s[f, i, j].imag)
        ratio = np.sqrt(miss / size)
        if ratio != ratio:
            return np.inf  # a singular step (an inverse of a zero pivot): no factor
        if ratio > worst:
            worst = ratio
    return worst

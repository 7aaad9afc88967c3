"""Full-band design: the unified objective plus ``rho_hf`` times the band-passed body acceleration.

The paper's finding that comfort-oriented control raises the 50-500 Hz structure-borne vibration asks for
a design that trades the two on purpose (``docs/model.md``, "Full-band design"). The 50-500 Hz body
acceleration enters the objective through a shaping filter ``W(s)`` appended to the design plant,

.. math:: \\xi' = A_f \\xi + B_f a_s, \\quad z_{hf} = C_f \\xi, \\quad a_s = c_a x + d_a u,
          \\quad J = J_{unified} + \\rho_{hf} \\int z_{hf}^2 \\, dt,

``W`` a second-order Butterworth high-pass at the lower band edge in series with a second-order
Butterworth low-pass at the upper edge (unit gain in the pass band, strictly proper: no force feedthrough),
each section in a scaled companion form whose entries are of the order of its corner frequency (a
polynomial realisation of the fourth-order band-pass would have coefficients of 1e13). ``rho_hf = 0``
returns the unweighted plant and cost unchanged, so that weight gives the unweighted design exactly.
The filter state is not a physical state: the controller carries it (:class:`~quartercar.control.lqg.
LqgController` estimates it with the plant's).
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..errors import InputError, ParameterWarning, check_finite_number
from ..model.statespace import Model
from ..specs.controllers import HF_BAND_HZ

__all__ = ["HF_BAND_HZ", "weighting_filter", "band_weighted_objective", "check_weighting_band"]


def weighting_filter(band_hz=HF_BAND_HZ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A_f, B_f, C_f)`` of the 4-state band-pass ``W(s)`` [input and output in the same unit].

    ``W(s) = s^2 / (s^2 + sqrt2 w1 s + w1^2) * w2^2 / (s^2 + sqrt2 w2 s + w2^2)``, ``w = 2 pi f``.
    """
    f1, f2 = (float(f) for f in band_hz)
    if not (0 < f1 < f2) or not math.isfinite(f2):
        raise InputError(f"the weighting band needs 0 < f_low < f_high [Hz], got {list(band_hz)!r}")
    w1, w2, r2 = 2 * math.pi * f1, 2 * math.pi * f2, math.sqrt(2.0)
    # high-pass (p = w1^2 X, r = w1 X', y = X''): y = u - p - sqrt2 r; low-pass (y, v = y' / w2)
    A_h, B_h, C_h, D_h = np.array([[0.0, w1], [-w1, -r2 * w1]]), np.array([0.0, w1]), np.array([-1.0, -r2]), 1.0
    A_l, B_l, C_l = np.array([[0.0, w2], [-w2, -r2 * w2]]), np.array([0.0, w2]), np.array([1.0, 0.0])
    A = np.zeros((4, 4))
    A[:2, :2], A[2:, :2], A[2:, 2:] = A_h, np.outer(B_l, C_h), A_l
    B = np.concatenate([B_h, B_l * D_h])
    C = np.concatenate([np.zeros(2), C_l])
    return A, B, C


def band_weighted_objective(
    plant: Model,
    Q: np.ndarray,
    R: np.ndarray,
    N: np.ndarray,
    hf_weight: float,
    band_hz=HF_BAND_HZ,
    outputs=("body_acc",),
) -> tuple[np.ndarray, ...]:
    """The design plant and cost with the weighting filter's state appended (``[x; xi]``).

    Parameters
    ----------
    plant : Model
        The plant as the loop runs it (with its actuator state when it has one).
    Q, R, N : ndarray
        The unified objective on ``plant`` (:func:`quartercar.control.lqr.unified_objective`).
    hf_weight : float
        ``rho_hf`` [-]: the weight of the band-passed body acceleration against the body acceleration's 1.
    band_hz : (float, float)
    outputs : sequence of str
        The accelerations weighed, each through its own copy of the filter (the whole car: each corner's
        ``*_body_acc``, so that the sum is the quarter car's at each corner of the decoupled car).

    Returns
    -------
    A, B_u, B_w, Q, R, N : ndarray
        Of the augmented plant; with ``hf_weight = 0`` the plant's own, unchanged.
    """
    check_finite_number(hf_weight, "hf_weight", minimum=0.0)
    if hf_weight == 0:
        return plant.A, plant.B_u, plant.B_w, Q, R, N
    A_f, B_f, C_f = weighting_filter(band_hz)
    n, nf, k = plant.n_states, A_f.shape[0], len(outputs)
    size = n + k * nf
    B_u, B_w = plant.B_u.reshape(n, -1), plant.B_w.reshape(n, -1)
    A = np.zeros((size, size))
    A[:n, :n] = plant.A
    B_u_aug = np.vstack([B_u, np.zeros((k * nf, B_u.shape[1]))])
    B_w_aug = np.vstack([B_w, np.zeros((k * nf, B_w.shape[1]))])
    Q_aug = np.zeros((size, size))
    Q_aug[:n, :n] = Q
    for j, name in enumerate(outputs):
        i = plant.output_names.index(name)
        rows = slice(n + j * nf, n + (j + 1) * nf)
        A[rows, :n], A[rows, rows] = np.outer(B_f, plant.C[i]), A_f
        B_u_aug[rows] = np.outer(B_f, np.atleast_1d(plant.D_u[i]))
        B_w_aug[rows] = np.outer(B_f, np.atleast_1d(plant.D_w[i]))
        h = np.zeros(size)
        h[rows] = C_f
        Q_aug += hf_weight * np.outer(h, h)
    N_aug = np.vstack([N, np.zeros((k * nf, N.shape[1]))])
    if np.ndim(plant.B_u) == 1:  # the corner's one force and one road
        B_u_aug, B_w_aug = B_u_aug[:, 0], B_w_aug[:, 0]
    return A, B_u_aug, B_w_aug, Q_aug, R, N_aug


def check_weighting_band(band_hz, control_rate_hz: float) -> None:
    """Warn when the weighting band reaches beyond the Nyquist frequency of the control rate."""
    nyquist = control_rate_hz / 2.0
    if band_hz[1] > nyquist:
        warnings.warn(
            f"the weighting band {band_hz[0]:g}-{band_hz[1]:g} Hz reaches beyond the Nyquist frequency "
            f"{nyquist:g} Hz of the {control_rate_hz:g} Hz control rate: the design weights the body "
            f"acceleration it can act on, up to {nyquist:g} Hz; above, the held commands' content is "
            "fixed by the sampling (their images of lower frequencies), which no weight can shape",
            ParameterWarning,
            stacklevel=3,
        )

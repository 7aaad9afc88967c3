"""LQR with the published "unified objective" (``docs/model.md``, "LQR").

.. math:: J = \\int a_s^2 + \\rho_1 d_{susp}^2 + \\rho_2 d_{tire}^2 + \\rho_3 v_s^2 + \\rho_4 v_{hub}^2 \\, dt

Every term is a model output ``z_i = c_i x + d_i u``; because the body acceleration
feels the force directly (``d_i = 1/m_s``), the cost has a cross term:
``Q = sum w_i c_i' c_i``, ``N = sum w_i c_i' d_i``, ``R = sum w_i d_i^2``. The gain is
``K = R^-1 (B' P + N')`` with ``P`` the stabilising solution of the continuous
algebraic Riccati equation ``A'P + PA - (PB + N) R^-1 (B'P + N') + Q = 0``. The road
velocity is an unknown disturbance (zero in the design).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from ..errors import InputError, check_finite_number
from ..model.statespace import Model, StateFeedback, closed_loop
from ..specs.controllers import DEFAULT_WEIGHTS, LqrWeights

__all__ = [
    "LqrWeights",
    "DEFAULT_WEIGHTS",
    "unified_objective",
    "lqr_gain",
    "LqrDesign",
    "design_lqr",
    "discretize_cost",
    "design_discrete_lqr",
    "discrete_lqr_gain",
    "dlqr",
]


def unified_objective(model: Model, weights: LqrWeights = DEFAULT_WEIGHTS) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(Q, R, N)`` of the unified objective on ``model``'s states and input.

    Returns
    -------
    Q : ndarray, shape (n, n)
    R : ndarray, shape (1, 1)
    N : ndarray, shape (n, 1)
    """
    n = model.n_states
    Q, N, R = np.zeros((n, n)), np.zeros((n, 1)), np.array([[weights.command_weight]])
    for name, w in weights.output_weights().items():
        c, d_u, _ = model.output(name)
        Q += w * np.outer(c, c)
        N[:, 0] += w * c * d_u
        R[0, 0] += w * d_u * d_u
    return Q, R, N


def lqr_gain(
    A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, N: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Continuous LQR with cross term: ``K = R^-1 (B' P + N')``.

    Parameters
    ----------
    A : (n, n), B : (n, m), Q : (n, n), R : (m, m), N : (n, m), optional

    Returns
    -------
    K : ndarray, shape (m, n)
    P : ndarray, shape (n, n)

    Examples
    --------
    Scalar ``x' = x + u`` with ``J = int x^2 + u^2``: ``K = 1 + sqrt(2)``.

    >>> K, P = lqr_gain(np.array([[1.0]]), np.array([[1.0]]), np.array([[1.0]]), np.array([[1.0]]))
    >>> round(float(K[0, 0]), 6)
    2.414214
    """
    B = np.atleast_2d(B).reshape(A.shape[0], -1)
    N = np.zeros_like(B) if N is None else np.asarray(N).reshape(B.shape)
    if np.any(np.linalg.eigvalsh(np.atleast_2d(R)) <= 0):
        raise InputError(
            "the control weight R is not positive: the force does not appear in the cost; "
            "give LqrWeights(command_weight=...) > 0"
        )
    try:
        P = scipy.linalg.solve_continuous_are(A, B, Q, R, s=N)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise InputError(
            f"the Riccati equation has no stabilising solution ({exc}); "
            "check that the model is stabilisable and the weights detectable"
        ) from None
    K = np.linalg.solve(R, B.T @ P + N.T)
    return K, P


@dataclass(frozen=True)
class LqrDesign:
    """An LQR design: the feedback law and what produced it.

    Attributes
    ----------
    feedback : StateFeedback
        ``u = -K x``, gains [N/m] on displacements, [N s/m] on velocities, [-] on force states.
    riccati : ndarray
        ``P``.
    weights : LqrWeights
    model : str
    closed_loop_poles : ndarray
        [rad/s]
    """

    feedback: StateFeedback
    riccati: np.ndarray
    weights: LqrWeights
    model: str
    closed_loop_poles: np.ndarray = field(repr=False)

    @property
    def gain(self) -> np.ndarray:
        return self.feedback.gain

    def to_dict(self) -> dict:
        return {
            "model": self.model,
            "weights": list(self.weights.as_tuple()),
            "gain": self.feedback.to_dict(),
            "closed_loop_poles": [{"real": float(p.real), "imag": float(p.imag)} for p in self.closed_loop_poles],
        }

    def to_frame(self):
        """Gains by state as a one-column :class:`pandas.DataFrame`."""
        import pandas as pd

        return pd.DataFrame({self.model: self.feedback.to_dict()})


def design_lqr(model: Model, weights: LqrWeights = DEFAULT_WEIGHTS) -> LqrDesign:
    """Continuous LQR of the unified objective on ``model`` (ideal actuator or with actuator state).

    Examples
    --------
    >>> from quartercar import build_model
    >>> design = design_lqr(build_model("lfm"))
    >>> bool(np.all(design.closed_loop_poles.real < 0))
    True
    """
    Q, R, N = unified_objective(model, weights)
    K, P = lqr_gain(model.A, model.B_u[:, None], Q, R, N)
    feedback = StateFeedback(K[0], model.state_names)
    poles = closed_loop(model, feedback).poles
    return LqrDesign(feedback, P, weights, model.name, poles)


def van_loan_halvings(A: np.ndarray, period_s: float) -> int:
    """How many times to halve ``period_s`` before a Van Loan block exponential (which holds ``e^{-A' T}``, and
    loses ``e^{2 |lambda| T}`` of its digits to cancellation): none while the fastest decay ``max |Re lambda| T``
    stays below 4 (the built-in models at 1 kHz: 0.6), enough to bring it there otherwise (a light top mount:
    8 000)."""
    fastest = float(np.abs(np.linalg.eigvals(A).real).max(initial=0.0)) * period_s
    return math.ceil(math.log2(fastest / 4.0)) if fastest > 4.0 else 0


def discretize_cost(
    A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, N: np.ndarray, period_s: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """ZOH plant and exact sampled cost over one period (Van Loan).

    With ``u`` held over ``[0, T)``, ``int_0^T [x; u]' [[Q, N], [N', R]] [x; u] dt =
    [x_0; u]' [[Q_d, N_d], [N_d', R_d]] [x_0; u]``. Van Loan's block exponential holds ``e^{-A' T}``, which
    overflows for a stiff mode (a light top mount: ``|lambda| T`` in the thousands); then it is taken over
    ``T / 2^k`` and the period assembled by doubling, ``cost(2t) = cost(t) + Phi(t)' cost(t) Phi(t)``.

    Returns
    -------
    Phi, Gamma, Q_d, R_d, N_d
    """
    n, m = A.shape[0], B.shape[1]
    a_aug = np.zeros((n + m, n + m))
    a_aug[:n, :n], a_aug[:n, n:] = A, B
    q_aug = np.block([[Q, N], [N.T, R]])
    size = n + m
    van_loan = np.zeros((2 * size, 2 * size))
    van_loan[:size, :size] = -a_aug.T
    van_loan[:size, size:] = q_aug
    van_loan[size:, size:] = a_aug
    halvings = van_loan_halvings(a_aug, period_s)
    e = scipy.linalg.expm(van_loan * (period_s / 2**halvings))
    phi_aug = e[size:, size:]
    cost = phi_aug.T @ e[:size, size:]
    for _ in range(halvings):
        cost = cost + phi_aug.T @ cost @ phi_aug
        phi_aug = phi_aug @ phi_aug
    cost = 0.5 * (cost + cost.T)
    return phi_aug[:n, :n], phi_aug[:n, n:], cost[:n, :n], cost[n:, n:], cost[:n, n:]


def design_discrete_lqr(model: Model, period_s: float, weights: LqrWeights = DEFAULT_WEIGHTS) -> LqrDesign:
    """Discrete LQR at the control period: ``dlqr`` on the ZOH plant with the exactly sampled cost.

    ``u_k = -K x_k`` held over each period minimises the same continuous objective as
    :func:`design_lqr` among held commands. As ``period_s -> 0`` the gain tends to the
    continuous one (tested).
    """
    check_finite_number(period_s, "control period [s]", strictly_positive=True)
    Q, R, N = unified_objective(model, weights)
    K, P, phi, gamma = discrete_lqr_gain(model.A, model.B_u, Q, R, N, period_s)
    feedback = StateFeedback(K, model.state_names)
    poles = np.log(np.linalg.eigvals(phi - np.outer(gamma, K)).astype(complex)) / period_s
    return LqrDesign(feedback, P, weights, f"{model.name} (discrete, T = {period_s:g} s)", poles)


def discrete_lqr_gain(
    A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, N: np.ndarray, period_s: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``dlqr`` of a single-input plant ``x' = A x + B u`` with the exactly sampled cost of ``(Q, R, N)``.

    Returns
    -------
    K : ndarray, shape (n,)
        ``u_k = -K x_k``.
    P : ndarray, shape (n, n)
        The discrete Riccati solution.
    Phi, Gamma : ndarray
        The ZOH plant over ``period_s``.
    """
    phi, gamma, q_d, r_d, n_d = discretize_cost(A, np.reshape(B, (-1, 1)), Q, R, N, period_s)
    K, P = dlqr(phi, gamma, q_d, r_d, n_d)
    return K[0], P, phi, gamma[:, 0]


def dlqr(
    phi: np.ndarray, gamma: np.ndarray, Q: np.ndarray, R: np.ndarray, N: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``u_k = -K x_k`` minimising ``sum x'Qx + 2 x'N u + u'R u`` for ``x_(k+1) = phi x_k + gamma u_k``; ``(K, P)``."""
    try:
        P = scipy.linalg.solve_discrete_are(phi, gamma, Q, R, s=N)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise InputError(f"the discrete Riccati equation has no stabilising solution ({exc})") from None
    return np.linalg.solve(R + gamma.T @ P @ gamma, gamma.T @ P @ phi + N.T), P

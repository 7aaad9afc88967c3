"""Exact discretisation: the plant over one plant step (ZOH) and the lifted maps over one control period.

See :mod:`quartercar.engine.loop` for how the engine uses them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.linalg

from ..errors import unknown_name_error
from ..model.statespace import Model
from ..specs.run import LoopSettings

__all__ = ["discretize", "LiftedPlant"]


def discretize(A: np.ndarray, B: np.ndarray, step_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation: ``Phi = e^{A h}``, ``Gamma = int_0^h e^{A s} ds B``.

    Uses one matrix exponential of ``[[A, B], [0, 0]] h`` (valid for singular ``A``).
    """
    n, m = A.shape[0], B.shape[1]
    block = np.zeros((n + m, n + m))
    block[:n, :n] = A
    block[:n, n:] = B
    e = scipy.linalg.expm(block * step_s)
    return e[:n, :n], e[:n, n:]


_DISCRETE: dict = {}


def discretize_cached(A: np.ndarray, B: np.ndarray, step_s: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`discretize`, made once per matrices and step (sweeps over control rates repeat them)."""
    key = (A.tobytes(), B.tobytes(), A.shape, B.shape, float(step_s))
    if key not in _DISCRETE:
        if len(_DISCRETE) >= 64:
            del _DISCRETE[next(iter(_DISCRETE))]
        _DISCRETE[key] = discretize(A, B, step_s)
    return _DISCRETE[key]


_LIFTED: dict = {}


class LiftedPlant:
    """The exact maps over one control period, for states and for plant-rate outputs.

    Parameters
    ----------
    plant : Model
    loop : LoopSettings
    outputs : sequence of str
        Outputs to reconstruct at the plant rate.
    """

    def __init__(self, plant: Model, loop: LoopSettings, outputs: Sequence[str]):
        n, N = plant.n_states, loop.steps_per_period
        r = loop.delay_steps % N
        idx = []
        for name in outputs:
            if name not in plant.output_names:
                raise unknown_name_error("output", name, plant.output_names, f"model '{plant.name}'")
            idx.append(plant.output_names.index(name))
        C, D_u, D_w = plant.C[idx], plant.D_u[idx], plant.D_w[idx]
        phi, gamma = discretize(plant.A, np.column_stack([plant.B_u, plant.B_w]), loop.plant_step_s)
        self.phi_step, self.gamma_u_step, self.gamma_w_step = phi, gamma[:, 0], gamma[:, 1]
        powers = [np.eye(n)]
        for _ in range(N):
            powers.append(powers[-1] @ phi)
        P = np.array([p @ self.gamma_u_step for p in powers[:N]])  # P[m] = Phi^m Gamma_u
        Q = np.array([p @ self.gamma_w_step for p in powers[:N]])
        self.phi_period = powers[N]
        self.g_old = P[N - 1 - np.arange(r)].sum(axis=0) if r else np.zeros(n)
        self.g_new = P[N - 1 - np.arange(r, N)].sum(axis=0)
        self.g_road = Q[::-1].T.copy()  # column l: Phi^(N-1-l) Gamma_w
        p = len(idx)
        # Output y_i (step i of the period) = C Phi^i x_k + (effects of the commands and road samples
        # before step i) + the feedthroughs at step i; all closed forms of cumulative sums of C P[m].
        out_state = np.einsum("pn,inm->ipm", C, np.array(powers[:N]))
        cp = np.vstack([np.zeros((1, p)), np.cumsum(P @ C.T, axis=0)])  # cp[m] = sum_{j<m} C P[j]
        i = np.arange(N)
        out_old = cp[i] - cp[i - np.minimum(i, r)] + np.outer(i < r, D_u)
        out_new = cp[np.maximum(i - r, 0)] + np.outer(i >= r, D_u)
        cq = Q @ C.T  # (N, p): C Phi^m Gamma_w
        lag = i[:, None] - 1 - i[None, :]  # step i feels road sample l < i through Phi^(i-1-l)
        out_road = np.where((lag >= 0)[:, None, :], cq[np.clip(lag, 0, None)].transpose(0, 2, 1), 0.0)
        out_road[i, :, i] = D_w
        # output_maps[j]: (n + 2 + N, N); the row [x_k, u_old_k, u_new_k, w_[k]] of period k times it gives
        # output j at the N plant steps of the period
        maps = np.concatenate([out_state, out_old[:, :, None], out_new[:, :, None], out_road], axis=2)
        self.output_maps = np.ascontiguousarray(maps.transpose(1, 2, 0))
        self.outputs = tuple(outputs)
        self.n_states, self.steps, self.delay_periods, self.delay_remainder = n, N, loop.delay_steps // N, r
        self.period_s = loop.control_period_s

    @classmethod
    def of(cls, plant: Model, loop: LoopSettings, outputs: Sequence[str]) -> LiftedPlant:
        """The lifted maps, made once per plant, loop and outputs (a small cache: sweeps and studies repeat them)."""
        key = (
            plant.state_names,
            plant.output_names,
            loop,
            tuple(outputs),
            *(np.asarray(a).tobytes() for a in (plant.A, plant.B_u, plant.B_w, plant.C, plant.D_u, plant.D_w)),
        )
        lifted = _LIFTED.pop(key, None) or cls(plant, loop, outputs)
        _LIFTED[key] = lifted  # most recent last
        while len(_LIFTED) > 16:
            del _LIFTED[next(iter(_LIFTED))]
        return lifted

    def closed_loop_matrix(self, gain: np.ndarray) -> np.ndarray:
        """Control-rate transition of ``[x_k, u_{k-1}, ..., u_{k-q-1}]`` under ``u_k = -K x_k``."""
        n, q = self.n_states, self.delay_periods
        m = n + q + 1
        M = np.zeros((m, m))
        M[:n, :n] = self.phi_period
        M[:n, n + q] += self.g_old  # u_{k-q-1}
        if q == 0:
            M[:n, :n] -= np.outer(self.g_new, gain)
        else:
            M[:n, n + q - 1] += self.g_new  # u_{k-q}
        M[n, :n] = -gain  # history shifts: newest first
        for j in range(1, q + 1):
            M[n + j, n + j - 1] = 1.0
        return M

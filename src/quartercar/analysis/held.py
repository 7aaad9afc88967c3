"""The plant at its own rate under a held command: the half of the sampled-data spectra that needs no lifting.

``docs/model.md``, "Exact sampled-data analysis". Between control instants the plant is linear time-invariant at
its step ``h``: ``x_(n+1) = Phi x_n + g_u u~_n + g_e e_n``, ``y_n = c x_n + d_u u~_n + d_e e_n`` (the road filter's
state included, ``e`` unit white per step). The held command ``u~`` repeats the command ``c_k`` of instant ``k``
for the ``N`` steps from ``k N + d`` (``d = q N + r``, the loop delay in steps), so its transform is
``c(e^{jNw}) Hold(w)`` with ``Hold(w) = e^{-j w d} sum_(i<N) e^{-j w i}``. With the lifted command's transfer
``T_c`` from the period's inputs ``W_k``, the output's transform is ``sum_l a_l(w) W_l(e^{jNw})`` with

.. math:: a_l = G_e(w) e^{-j w l} [l < N] + G_u(w) \\mathrm{Hold}(w) T_{c,l}(e^{jNw}),

and its time-averaged spectrum is ``(1/N) sum_l |a_l|^2``. Summed over ``l`` this needs, besides the plant-rate
transfers ``G_e, G_u`` of every output, only two scalars of the command: ``S_c = sum_l |T_c,l|^2`` and
``sigma = sum_(l<N) e^{j w l} T_c,l``, whose road part ``sum_l e^{j w l} Phi^(N-1-l) g_e`` is a geometric sum in
closed form. The cost per frequency is then independent of ``N`` (the lifted form's is proportional to it).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["HeldPlant"]


@dataclass
class HeldPlant:
    """The plant's exact step with the road filter, its outputs, the hold's length and delay.

    Attributes
    ----------
    Phi, Phi_N : ndarray
        ``(n_x, n_x)``: one step and ``N`` steps.
    g_u, g_e : ndarray
        ``(n_x,)``: from the held command [N] and from the road's unit white noise.
    outputs : dict
        Output name -> ``(c (n_x,), d_u, d_e)``.
    steps, shift : int
        ``N`` steps per control period; the delay ``d`` in steps.
    """

    Phi: np.ndarray
    Phi_N: np.ndarray
    g_u: np.ndarray
    g_e: np.ndarray
    outputs: dict
    steps: int
    shift: int

    def __post_init__(self) -> None:
        values, V = np.linalg.eig(self.Phi)
        # the plant's modes are distinct and well separated: one division per mode and frequency; else a solve each
        self._modal = (values, V, np.linalg.inv(V)) if np.linalg.cond(V) < 1e8 else None

    def _resolved(self, z: np.ndarray, zN: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``x = (z I - Phi)^-1 [g_u, g_e, (I - zN Phi^N) g_e]`` as ``(basis, coefficients (F, n, 3))`` with
        ``x = basis @ coefficients``: the modal basis ``V`` (one division per mode), or the identity (a solve)."""
        columns = np.column_stack([self.g_u, self.g_e, np.zeros_like(self.g_e)])
        far = self.Phi_N @ self.g_e
        if self._modal is None:
            n = self.Phi.shape[0]
            rhs = np.broadcast_to(columns, (z.size, n, 3)).copy()
            rhs[:, :, 2] = self.g_e[None, :] - zN[:, None] * far[None, :]
            return np.eye(n), np.linalg.solve(z[:, None, None] * np.eye(n)[None] - self.Phi[None], rhs)
        values, V, inverse = self._modal
        modal, far_modal = inverse @ columns, inverse @ far
        rhs = np.broadcast_to(modal, (z.size,) + modal.shape).copy()
        rhs[:, :, 2] = modal[None, :, 1] - zN[:, None] * far_modal[None, :]
        return V, rhs / (z[:, None] - values[None, :])[:, :, None]

    def transfers(self, names: Sequence[str], omega: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(G_e, G_u Hold, road)`` at ``omega`` [rad/step]: ``(K, F)`` each for the outputs, and ``(F, n_x)`` the
        road's geometric sum ``sum_(l<N) e^{j w l} Phi^(N-1-l) g_e`` (the state part of ``B_road v``)."""
        N = self.steps
        z, zN = np.exp(1j * omega), np.exp(-1j * N * omega)
        basis, x = self._resolved(z, zN)
        rows = np.array([self.outputs[name][0] for name in names]) @ basis  # (K, n)
        d_u = np.array([self.outputs[name][1] for name in names])[:, None]
        d_e = np.array([self.outputs[name][2] for name in names])[:, None]
        g_u, g_e = (rows @ x[:, :, j].T for j in (0, 1))  # (K, F)
        with np.errstate(invalid="ignore", divide="ignore"):  # sum_(i<N) e^{-j w i}, N at w = 0
            dirichlet = np.where(np.abs(1 - 1 / z) > 1e-9, (1 - zN) / (1 - 1 / z), N)
        hold = np.exp(-1j * self.shift * omega) * dirichlet
        road = (1 / zN)[:, None] * (x[:, :, 2] @ basis.T)  # e^{jNw} (e^{jw} - Phi)^-1 (I - e^{-jNw} Phi^N) g_e
        return g_e + d_e, (g_u + d_u) * hold[None, :], road

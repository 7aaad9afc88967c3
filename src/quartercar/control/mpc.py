"""Linear MPC at the control rate, solved with OSQP (``docs/model.md``, "Controllers beyond LQR").

Design model: the simulated plant (with its actuator state when it has one), ZOH-discretised
at the control period T, with the unified objective sampled exactly over each period
(:func:`~quartercar.control.lqr.discretize_cost`: ``Q_d``, ``R_d``, ``N_d``; with an actuator
state ``R_d`` is positive because the held command drives the force within the period). Horizon
``N``; terminal cost ``x_N' P x_N`` with ``P`` from the discrete Riccati equation; bound
``|u_i| <= F_max``; full-state measurement; optional preview of the road ahead.

Condensed QP in the scaled variable ``v = U / F_max`` (so the bound is ``|v| <= 1`` and the
Hessian is of order one): ``min 1/2 v' H v + (G x_0 + g_w)' v``. Two facts make it exact and fast:

* with the Riccati terminal cost the unconstrained optimum's first move is the discrete LQR
  command ``-K x`` for every horizon, so whenever the unconstrained optimum ``-H^-1 (G x_0 + g_w)``
  satisfies the bound it *is* the constrained optimum (convex QP, feasible unconstrained minimiser)
  and no solver call is needed (``shortcut=True``);
* otherwise OSQP solves the QP, warm-started from the previous solution shifted by one period.

A solver failure (status other than solved) is recorded with its time and status, and the
command falls back to ``fallback``: ``"lqr"`` (the discrete LQR command clipped to the bound,
default) or ``"hold"`` (the last command). Never a NaN.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import scipy.sparse

from ..errors import InputError, check_finite_number, unknown_name_error
from ..model.statespace import Model
from .lqr import DEFAULT_WEIGHTS, LqrWeights, discretize_cost, unified_objective

__all__ = ["MpcController", "SolveStatistics"]

FALLBACKS = ("lqr", "hold")


@dataclass
class SolveStatistics:
    """Per-period record of an MPC run.

    Attributes
    ----------
    solve_time_s : list of float
        OSQP run time of each QP solved [s] (periods served by the shortcut are not included).
    iterations : list of int
    shortcut_periods : int
        Periods whose unconstrained optimum met the bound (no QP needed).
    failures : list of (time_s, status)
    """

    solve_time_s: list = field(default_factory=list)
    iterations: list = field(default_factory=list)
    shortcut_periods: int = 0
    failures: list = field(default_factory=list)
    compiled_time_s: float = 0.0
    compiled_solves: int = 0
    compiled_iterations: int = 0

    def summary(self, period_s: float) -> dict:
        t = np.asarray(self.solve_time_s)
        out: dict = {
            "qp_solves": int(t.size) + self.compiled_solves,
            "shortcut_periods": self.shortcut_periods,
            "failures": len(self.failures),
            "control_period_s": period_s,
        }
        if self.compiled_time_s:
            out.update(
                {
                    "solver": "compiled active set",
                    "loop_time_s": self.compiled_time_s,
                    "iterations_mean": self.compiled_iterations / max(self.compiled_solves, 1),
                }
            )
            return out
        if t.size:
            out.update(
                {
                    "solve_time_p50_s": float(np.percentile(t, 50)),
                    "solve_time_p99_s": float(np.percentile(t, 99)),
                    "solve_time_max_s": float(t.max()),
                    "iterations_p50": float(np.median(self.iterations)),
                    "iterations_max": int(np.max(self.iterations)),
                }
            )
        return out


class MpcController:
    """Linear MPC with OSQP; plugs into :func:`quartercar.engine.loop.simulate_loop`.

    Parameters
    ----------
    weights : LqrWeights
        Stage cost (the unified objective).
    horizon : int
        Prediction horizon N [control periods].
    force_limit_n : float
        ``F_max`` [N].
    preview_s : float
        Road-velocity preview [s] (0: none). Needs :meth:`set_road_force` (the engine calls it).
    fallback : {"lqr", "hold"}
    shortcut : bool
        Skip the solver when the unconstrained optimum meets the bound (exact; see module notes).
    eps : float
        OSQP absolute and relative tolerance (on the scaled variable).
    compiled : bool
        Run the whole loop compiled with the exact active-set box QP (:mod:`quartercar.control.boxqp`;
        default); False: OSQP called from Python each period (a road preview always takes this path).
    """

    name = "mpc"

    def __init__(
        self,
        weights: LqrWeights = DEFAULT_WEIGHTS,
        horizon: int = 20,
        force_limit_n: float = 1500.0,
        preview_s: float = 0.0,
        fallback: str = "lqr",
        shortcut: bool = True,
        eps: float = 1e-6,
        compiled: bool = True,
    ):
        if isinstance(horizon, bool) or not isinstance(horizon, (int, np.integer)) or horizon < 1:
            raise InputError(f"MPC horizon must be a whole number of periods >= 1, got {horizon!r}")
        if fallback not in FALLBACKS:
            raise unknown_name_error("MPC fallback", fallback, FALLBACKS)
        self.weights, self.horizon = weights, int(horizon)
        self.force_limit = check_finite_number(force_limit_n, "force_limit_n", strictly_positive=True)
        self.preview_s = check_finite_number(preview_s, "preview_s", minimum=0.0)
        self.fallback, self.shortcut, self.eps, self.compiled = fallback, shortcut, eps, compiled
        self.stats = SolveStatistics()
        self._road_force: np.ndarray | None = None

    # -- design ----------------------------------------------------------------------------------
    def reset(self, plant: Model, control_period_s: float) -> None:
        self.period = control_period_s
        n, N = plant.n_states, self.horizon
        Q, R, Nc = unified_objective(plant, self.weights)
        if R[0, 0] == 0 and "actuator_force" not in plant.state_names:
            raise InputError("the MPC cost does not depend on the command; check the model outputs")
        phi, gamma, q_d, r_d, n_d = discretize_cost(plant.A, plant.B_u[:, None], Q, R, Nc, control_period_s)
        P = scipy.linalg.solve_discrete_are(phi, gamma, q_d, r_d, s=n_d)
        self.lqr_gain = np.linalg.solve(r_d + gamma.T @ P @ gamma, gamma.T @ P @ phi + n_d.T)[0]
        # Prediction x_i = A^i x0 + sum_j A^(i-1-j) B u_j (+ road terms), i = 0..N
        powers = [np.eye(n)]
        for _ in range(N):
            powers.append(phi @ powers[-1])
        Sx = np.array(powers)  # (N+1, n, n)
        Su = np.zeros((N + 1, n, N))
        for i in range(1, N + 1):
            for j in range(i):
                Su[i, :, j] = (powers[i - 1 - j] @ gamma)[:, 0]
        Qbar = [q_d] * N + [P]
        # J = sum_i x_i'Q x_i + 2 x_i' N u_i + u_i' R u_i + x_N' P x_N, condensed in U
        H = np.zeros((N, N))
        G = np.zeros((N, n))
        for i in range(N + 1):
            H += Su[i].T @ Qbar[i] @ Su[i]
            G += Su[i].T @ Qbar[i] @ Sx[i]
            if i < N:
                e = np.zeros((1, N))
                e[0, i] = 1.0
                H += 2 * Su[i].T @ n_d @ e
                G += e.T @ n_d.T @ Sx[i]
                H[i, i] += r_d[0, 0]
        H = 0.5 * (H + H.T)
        self._Sx, self._Su, self._Qbar, self._nd = Sx, Su, Qbar, n_d
        scale = self.force_limit
        self.H = 2 * H * scale**2  # QP: 1/2 v' H v + f' v with U = scale v
        self.G = 2 * G * scale  # f = G x0 (+ preview term)
        self._unconstrained = -np.linalg.solve(self.H, np.eye(N))  # v* = this @ f
        import osqp

        self._solver = osqp.OSQP()
        self._solver.setup(
            P=scipy.sparse.triu(scipy.sparse.csc_matrix(self.H), format="csc"),
            q=np.zeros(N),
            A=scipy.sparse.identity(N, format="csc"),
            l=-np.ones(N),
            u=np.ones(N),
            verbose=False,
            warm_starting=True,
            polishing=False,
            eps_abs=self.eps,
            eps_rel=self.eps,
            max_iter=4000,
        )
        self._solved_status = osqp.SolverStatus.OSQP_SOLVED
        self._previous = np.zeros(N)
        self._last = 0.0
        self.stats = SolveStatistics()
        self._plant = plant

    def set_road_force(self, road_force: np.ndarray) -> None:
        """Give the controller the road ahead (for preview): the exact effect of each period's road samples on the
        state, ``(periods, states)``, as the engine computes it (``LiftedPlant.g_road``)."""
        if self.preview_s == 0:
            return
        self._road_force = np.asarray(road_force, dtype=float)
        self._preview_periods = min(self.horizon, int(round(self.preview_s / self.period)))
        self._preview = self._preview_map()[:, : self._preview_periods * self._Sx.shape[1]]

    def _preview_map(self) -> np.ndarray:
        """``W`` with ``f_preview = W @ [d_0; ...; d_{N-1}]``: the linear-term effect of known road effects.

        The road effects shift the predicted states, ``x_i += sum_{j<i} A^(i-1-j) d_j``; the condensed
        cost then gains ``2 (Su_i' Qbar_i + e_i N_d') x_i`` per stage (scaled like ``G``).
        """
        Sx, Su, Qbar, n_d = self._Sx, self._Su, self._Qbar, self._nd
        N, n = self.horizon, Sx.shape[1]
        W = np.zeros((N, N * n))
        for i in range(1, N + 1):
            row = 2 * Su[i].T @ Qbar[i]
            if i < N:
                row = row.copy()
                row[i] += 2 * n_d[:, 0]
            for j in range(i):
                W[:, j * n : (j + 1) * n] += row @ Sx[i - 1 - j]
        return W * self.force_limit

    def run_compiled(self, lifted, road_force: np.ndarray, limits):
        """The whole closed loop compiled (:mod:`quartercar.control.boxqp`): ``(X, U)``, or None with a road
        preview (the Python path then runs). Records the counts in :attr:`stats`."""
        if self._road_force is not None or not self.compiled:
            return None
        from .boxqp import mpc_loop

        start = time.perf_counter()
        X, U, counts = mpc_loop(
            lifted.phi_period,
            lifted.g_old,
            lifted.g_new,
            road_force,
            lifted.delay_periods,
            self.G,
            self.H,
            self._unconstrained,
            self.lqr_gain,
            self.force_limit,
            self.shortcut,
            self.fallback == "hold",
            200,
            1e-10,
            limits.force_limit_n or 0.0,
            (limits.rate_limit_n_per_s or 0.0) * self.period,
        )
        self.stats = SolveStatistics(
            shortcut_periods=int(counts[2]),
            compiled_time_s=time.perf_counter() - start,
            compiled_solves=int(counts[0]),
            compiled_iterations=int(counts[1]),
        )
        self.stats.failures = [(float("nan"), "not converged")] * int(counts[3])
        return X, U

    # -- control ---------------------------------------------------------------------------------
    def command(self, time_s: float, state: np.ndarray) -> float:
        f = self.G @ state
        if self._road_force is not None:
            k = int(round(time_s / self.period))
            ahead = self._road_force[k : k + self._preview_periods]
            f = f + self._preview[:, : ahead.size] @ ahead.ravel()
        v_free = self._unconstrained @ f
        if self.shortcut and np.all(np.abs(v_free) <= 1.0):
            self.stats.shortcut_periods += 1
            self._previous = np.append(v_free[1:], v_free[-1])
            self._last = float(v_free[0] * self.force_limit)
            return self._last
        self._solver.update(q=f)
        self._solver.warm_start(x=self._previous)
        start = time.perf_counter()
        result = self._solver.solve(raise_error=False)
        self.stats.solve_time_s.append(time.perf_counter() - start)
        self.stats.iterations.append(int(result.info.iter))
        if result.info.status_val != self._solved_status or not np.all(np.isfinite(result.x)):
            self.stats.failures.append((float(time_s), str(result.info.status)))
            if self.fallback == "lqr":
                u = float(np.clip(-self.lqr_gain @ state, -self.force_limit, self.force_limit))
            else:
                u = self._last
            self._last = u
            return u
        v = np.clip(result.x, -1.0, 1.0)
        self._previous = np.append(v[1:], v[-1])
        self._last = float(v[0] * self.force_limit)
        return self._last

"""A compiled box-constrained QP solver and the MPC loop that runs it (numba, cached on disk).

The bounded MPC solves, every control period, ``min 1/2 v' H v + f' v`` subject to ``-1 <= v <= 1``
(the condensed QP of :mod:`quartercar.control.mpc`, N = 20 variables). Called from Python, a solver
costs tens of microseconds of overhead per period, more than the solve; so the whole closed loop
(plant recursion, the exact unconstrained shortcut, the QP, the fallback) runs compiled here. No
library offers a box QP callable from numba, so this one is written by hand: the primal active-set
method (Nocedal and Wright, Algorithm 16.3) specialised to bounds, warm-started from the previous
period's solution shifted by one. It terminates finitely and is exact to rounding (tested against
OSQP QP by QP).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..engine.kernels import advance, limited

__all__ = ["box_qp", "mpc_loop"]


# Module-level kernels: a kernel defined inside a function would capture the dispatchers it calls as
# closure cells, which numba pickles into its cache key with a per-process id, so the on-disk cache
# would miss in every new process (0.5 s of compilation per command).
@njit(cache=True)
def solve_box(H, f, start, max_iter, tol):
    n = f.size
    v = np.empty(n)
    state = np.zeros(n, np.int64)  # 0 free, +1 at the upper bound, -1 at the lower bound
    for i in range(n):
        v[i] = min(max(start[i], -1.0), 1.0)
        if v[i] >= 1.0:
            state[i] = 1
        elif v[i] <= -1.0:
            state[i] = -1
    for iteration in range(max_iter):
        free = np.flatnonzero(state == 0)
        fixed = np.flatnonzero(state != 0)
        step = np.zeros(n)
        norm = 0.0
        if free.size:
            a = np.empty((free.size, free.size))
            b = np.empty(free.size)
            for r in range(free.size):
                i = free[r]
                acc = -f[i]
                for c in range(fixed.size):
                    acc -= H[i, fixed[c]] * v[fixed[c]]
                b[r] = acc
                for c in range(free.size):
                    a[r, c] = H[i, free[c]]
            target = np.linalg.solve(a, b)
            for r in range(free.size):
                step[free[r]] = target[r] - v[free[r]]
                norm = max(norm, abs(step[free[r]]))
        if norm <= tol:
            g = H @ v + f  # the multiplier of a bound is -g at the upper bound, +g at the lower
            worst, release = -tol, -1
            for c in range(fixed.size):
                i = fixed[c]
                multiplier = -g[i] if state[i] > 0 else g[i]
                if multiplier < worst:
                    worst, release = multiplier, i
            if release < 0:
                return v, iteration + 1, 0
            state[release] = 0
        else:
            alpha, block = 1.0, -1
            for r in range(free.size):
                i = free[r]
                if step[i] > 0.0:
                    reach = (1.0 - v[i]) / step[i]
                elif step[i] < 0.0:
                    reach = (-1.0 - v[i]) / step[i]
                else:
                    continue
                if reach < alpha:
                    alpha, block = reach, i
            for r in range(free.size):
                v[free[r]] += alpha * step[free[r]]
            if block >= 0:
                state[block] = 1 if step[block] > 0 else -1
                v[block] = float(state[block])
    return v, max_iter, 1


@njit(cache=True)
def loop(
    phi,
    g_old,
    g_new,
    road_force,
    q,
    G,
    H,
    free_map,
    lqr_gain,
    scale,
    shortcut,
    hold,
    max_iter,
    tol,
    force_limit,
    rate_step,
):
    K, n = road_force.shape
    N = G.shape[0]
    X = np.empty((K, n))
    U = np.zeros(K)
    x = np.zeros(n)
    scratch = np.empty(n)
    guess = np.zeros(N)
    counts = np.zeros(4, np.int64)  # QP solves, iterations, shortcut periods, failures
    previous = 0.0
    for k in range(K):
        for i in range(n):
            X[k, i] = x[i]
        f = G @ x
        v_free = free_map @ f
        if shortcut and np.max(np.abs(v_free)) <= 1.0:
            counts[2] += 1
            u = v_free[0] * scale
            guess[: N - 1] = v_free[1:]
            guess[N - 1] = v_free[N - 1]
        else:
            start = np.empty(N)
            start[: N - 1] = guess[1:]
            start[N - 1] = guess[N - 1]
            v, iterations, status = solve_box(H, f, start, max_iter, tol)
            counts[0] += 1
            counts[1] += iterations
            if status != 0:
                counts[3] += 1
                if hold:
                    u = previous
                else:
                    u = min(max(-(lqr_gain @ x), -scale), scale)
            else:
                u = v[0] * scale
                guess[: N - 1] = v[1:]
                guess[N - 1] = v[N - 1]
        u = limited(u, previous, force_limit, rate_step)
        U[k] = previous = u
        advance(phi, g_old, g_new, road_force[k], U, k, q, x, scratch)
    return X, U, counts


def box_qp(
    H: np.ndarray, f: np.ndarray, start: np.ndarray | None = None, max_iter: int = 200, tol: float = 1e-10
) -> tuple[np.ndarray, int, int]:
    """``argmin 1/2 v' H v + f' v`` subject to ``|v_i| <= 1`` (H symmetric positive definite).

    Returns ``(v, iterations, status)``; status 0 when the KKT conditions hold to ``tol``.
    """
    start = np.zeros(f.size) if start is None else np.asarray(start, dtype=float)
    return solve_box(np.ascontiguousarray(H, dtype=float), np.asarray(f, dtype=float), start, max_iter, tol)


def mpc_loop(*args):
    """The compiled closed loop of :meth:`quartercar.control.mpc.MpcController.run_compiled`."""
    return loop(*args)

"""The compiled closed loops and the pieces they share (numba; imported only on the compiled paths).

Every kernel is defined at module level: one defined inside a function captures the dispatchers it calls
as closure cells, which numba pickles into its on-disk cache key with a per-process id, so the cache
would miss in every new process (0.5 s of compilation per command).

``limited`` applies the actuator's rate and force limits to a command (0: no limit), in the order of
:meth:`quartercar.simulation.ActuatorLimits.apply`; ``advance`` steps the plant over control period
``k`` with the commands held in it (``u_(k-q-1)`` for the delay remainder, then ``u_(k-q)``).
"""

import numpy as np
from numba import njit


@njit(cache=True)
def limited(u, previous, force_limit, rate_step):
    if rate_step > 0:
        u = min(max(u, previous - rate_step), previous + rate_step)
    if force_limit > 0:
        u = min(max(u, -force_limit), force_limit)
    return u


@njit(cache=True)
def advance(phi, g_old, g_new, road_force_k, U, k, q, x, scratch):
    """``x`` in place, one period on (``scratch``: a work vector of its size; no allocation per period)."""
    u_old = U[k - q - 1] if k - q - 1 >= 0 else 0.0
    u_new = U[k - q] if k - q >= 0 else 0.0
    n = x.size
    for i in range(n):
        acc = g_old[i] * u_old + g_new[i] * u_new + road_force_k[i]
        for j in range(n):
            acc += phi[i, j] * x[j]
        scratch[i] = acc
    for i in range(n):
        x[i] = scratch[i]


@njit(cache=True)
def state_feedback_blocks(phi, g_old, g_new, road_force, gain, q, force_limit, rate_step, a, x, U, rows):
    """The control-rate recursion of a linear state-feedback loop (the engine, :mod:`quartercar.simulation`).

    It runs the periods from ``a`` on whose road forces ``G_w w_[k]`` are given, with the state ``x``
    carried in place and the commands written into ``U``, and fills ``rows`` with their states and held
    commands (the first ``n + 2`` entries of the rows that the engine maps to the outputs), so
    that no state or road-force array of the record's length is made.
    """
    n = phi.shape[0]
    scratch = np.empty(n)
    previous = U[a - 1] if a > 0 else 0.0
    for k in range(a, a + road_force.shape[0]):
        row = rows[k - a]
        u = 0.0
        for i in range(n):
            row[i] = x[i]
            u -= gain[i] * x[i]
        u = limited(u, previous, force_limit, rate_step)
        U[k] = previous = u
        row[n] = U[k - q - 1] if k - q - 1 >= 0 else 0.0
        row[n + 1] = U[k - q] if k - q >= 0 else 0.0
        advance(phi, g_old, g_new, road_force[k - a], U, k, q, x, scratch)


@njit(cache=True)
def lqg_loop(
    phi_p, go_p, gn_p, road_force, q_p, phi, g_old, g_new, q, C_x, C, M, K, noise, c_prev, force_limit, rate_step
):
    """The closed loop of :meth:`quartercar.control.lqg.LqgController.run_compiled` (``C_x``: the sensors on
    the plant's states; ``C``: on the estimate's, which may carry a weighting filter's states after them;
    ``c_prev``: the weight of the previous command, nonzero with the command low-pass)."""
    n_periods, n = road_force.shape
    X = np.empty((n_periods, n))
    U = np.zeros(n_periods)
    innovations = np.empty((n_periods, C.shape[0]))
    x, scratch = np.zeros(n), np.empty(n)
    estimate = np.zeros(phi.shape[0])
    history = np.zeros(q + 2)
    for k in range(n_periods):
        X[k] = x
        held = history[q]
        prior = phi @ estimate + g_old * history[q + 1] + g_new * held
        innovation = C_x @ x + noise[k] - C @ prior
        estimate = prior + M @ innovation
        innovations[k] = innovation
        for i in range(q + 1, 0, -1):
            history[i] = history[i - 1]
        predicted = estimate
        for j in range(q):
            predicted = phi @ predicted + g_old * history[q - j + 1] + g_new * history[q - j]
        u = limited(-(K @ predicted) + c_prev * history[1], history[1], force_limit, rate_step)
        history[0] = U[k] = u
        advance(phi_p, go_p, gn_p, road_force[k], U, k, q_p, x, scratch)
    return X, U, innovations


__all__ = ["limited", "advance", "state_feedback_blocks", "lqg_loop"]

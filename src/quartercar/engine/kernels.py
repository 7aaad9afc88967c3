"""The compiled closed loops and the pieces they share (numba; imported only on the compiled paths).

Every kernel is defined at module level: one defined inside a function captures the dispatchers it calls
as closure cells, which numba pickles into its on-disk cache key with a per-process id, so the cache
would miss in every new process (0.5 s of compilation per command).

``limited`` applies the actuator's rate and force limits to a command (0: no limit), in the order of
:meth:`quartercar.engine.limits.ActuatorLimits.apply`; ``advance`` steps the plant over control period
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
    """The control-rate recursion of a linear state-feedback loop (the engine, :mod:`quartercar.engine.loop`).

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


@njit(cache=True)
def discrete_loop(phi_p, go_p, gn_p, road_force, q_p, M_x, M_u, A, B, C, D, noise, force_limit, rate_step):
    """The closed loop of a ``DiscreteController`` (``M_x`` on the plant's
    states; ``noise``: the sensors' noise per period, already scaled)."""
    n_periods, n = road_force.shape
    X = np.empty((n_periods, n))
    U = np.zeros(n_periods)
    x, scratch = np.zeros(n), np.empty(n)
    xi = np.zeros(A.shape[0])
    for k in range(n_periods):
        X[k] = x
        held = U[k - q_p - 1] if k - q_p - 1 >= 0 else 0.0
        m = M_x @ x + M_u * held + noise[k]
        u = limited(C @ xi + D @ m, U[k - 1] if k > 0 else 0.0, force_limit, rate_step)
        xi = A @ xi + B @ m
        U[k] = u
        advance(phi_p, go_p, gn_p, road_force[k], U, k, q_p, x, scratch)
    return X, U


@njit(cache=True)
def _blend(F, s, out):
    """The force table at valve state ``s`` (linear between neighbouring levels) into ``out``."""
    L = F.shape[0]
    if L == 1:
        out[:] = F[0]
        return
    s = min(max(s, 0.0), L - 1.0)
    i = min(int(np.floor(s)), L - 2)
    theta = s - i
    for j in range(F.shape[1]):
        out[j] = (1.0 - theta) * F[i, j] + theta * F[i + 1, j]


@njit(cache=True)
def _table_force(V, Fs, v):
    m = V.size
    if v <= V[0]:
        return Fs[0] + (v - V[0]) * (Fs[1] - Fs[0]) / (V[1] - V[0])
    if v >= V[m - 1]:
        return Fs[m - 1] + (v - V[m - 1]) * (Fs[m - 1] - Fs[m - 2]) / (V[m - 1] - V[m - 2])
    j = np.searchsorted(V, v) - 1
    return Fs[j] + (v - V[j]) * (Fs[j + 1] - Fs[j]) / (V[j + 1] - V[j])


@njit(cache=True)
def _damper_velocity(V, Fs, a, d, c):
    """The ``v`` that solves ``v (1 - d c) + d F(v) = a`` exactly (``F`` piecewise linear, the left side
    increasing): the massless node's algebraic equation with the damper's residual force in it."""
    if d == 0.0:
        return a
    m = V.size
    k = 1.0 - d * c
    g_lo = V[0] * k + d * Fs[0]
    if a <= g_lo:  # the lower extrapolation
        slope = k + d * (Fs[1] - Fs[0]) / (V[1] - V[0])
        return V[0] + (a - g_lo) / slope
    for j in range(m - 1):
        g_hi = V[j + 1] * k + d * Fs[j + 1]
        if a <= g_hi:
            return V[j] + (a - g_lo) * (V[j + 1] - V[j]) / (g_hi - g_lo)
        g_lo = g_hi
    slope = k + d * (Fs[m - 1] - Fs[m - 2]) / (V[m - 1] - V[m - 2])
    return V[m - 1] + (a - g_lo) / slope


@njit(cache=True)
def _stop_force(stops, defl, x):
    """The end stops' extension force: ``stops = [c_bump, c_rebound, k_bump, k_rebound]`` on ``d = defl x``."""
    if stops[2] == 0.0 and stops[3] == 0.0:
        return 0.0
    d = 0.0
    for i in range(x.size):
        d += defl[i] * x[i]
    return stops[2] * max(-stops[0] - d, 0.0) - stops[3] * max(d - stops[1], 0.0)


@njit(cache=True)
def _damper_state(s, x, cv, dv, c_nom, V, F, Fs, stops, defl):
    """At valve state ``s``: the nearest level, the damper's velocity and force, and the stop force."""
    L = c_nom.size
    lvl = min(max(int(np.floor(s + 0.5)), 0), L - 1)
    _blend(F, s, Fs)
    stop = _stop_force(stops, defl, x)
    a = 0.0
    for i in range(x.size):
        a += cv[lvl, i] * x[i]
    v = _damper_velocity(V, Fs, a + dv[lvl] * stop, dv[lvl], c_nom[lvl])
    return lvl, v, _table_force(V, Fs, v), stop


@njit(cache=True)
def damper_loop(
    phis, gus, gws, Cs, Dus, Dws, cv, dv, c_nom, V, F, w, N, q, decay, mean, mode, law, stops, defl, s0, Y, rec, targets
):
    """The loop of a nonlinear, valve-lagged damper with end stops at the plant rate (``quartercar.engine.damper``).

    Per plant step: the valve state ``s`` picks the nearest level's exact linear maps (its coefficient
    ``c_nom`` inside them); the damper force ``F(v; s)`` of the blended table and the stop force enter as the
    residual input ``u = c_nom v - F + F_stop``, held over the step, with ``v`` solved exactly with ``u`` in
    it. At each control instant the law (``law = [alpha, c_sky, c_ground, i_body, i_hub, c_min, c_max]``;
    ``mode`` 0 stepped, 1 continuous, 2 on-off, 3 fixed at ``s0``) sets the valve target, in force ``q``
    periods later; the valve follows it, ``s <- target + (s - target) decay`` per step (exact for a first-order
    lag; ``decay = 0``: at once), and the damper sees the valve's mean over the step, ``target + (s - target)
    mean`` (``mean = tau / h (1 - decay)``), so that a lag tending to 0 tends to the valve at once.
    ``rec`` rows: damper force, damper velocity, valve state (the step's mean), stop force.
    """
    L, n = gus.shape
    Fs = np.empty(V.size)
    x, scratch = np.zeros(n), np.empty(n)
    s = target = s0
    c_min, c_max = law[5], law[6]
    spacing = (c_max - c_min) / (L - 1) if L > 1 else 1.0
    for j in range(w.size):
        k = j // N
        if j % N == 0 and mode != 3:
            _, v, _, _ = _damper_state(s, x, cv, dv, c_nom, V, F, Fs, stops, defl)
            request = 0.0
            if v != 0.0:
                request = (law[0] * law[1] * x[int(law[3])] - (1.0 - law[0]) * law[2] * x[int(law[4])]) / v
            c = min(max(request, c_min), c_max)
            if L == 1:
                targets[k] = 0.0
            elif mode == 0:
                targets[k] = np.floor((c - c_min) / spacing + 0.5)
            elif mode == 1:
                targets[k] = (c - c_min) / spacing
            else:
                targets[k] = L - 1.0 if request > c_min else 0.0
            target = targets[k - q] if k >= q else s0
            if decay == 0.0:
                s = target
        seen = target + (s - target) * mean
        lvl, v, force, stop = _damper_state(seen, x, cv, dv, c_nom, V, F, Fs, stops, defl)
        u = c_nom[lvl] * v - force + stop
        for o in range(Y.shape[0]):
            acc = Dus[lvl, o] * u + Dws[lvl, o] * w[j]
            for i in range(n):
                acc += Cs[lvl, o, i] * x[i]
            Y[o, j] = acc
        rec[0, j], rec[1, j], rec[2, j], rec[3, j] = force, v, seen, stop
        for i in range(n):
            acc = gus[lvl, i] * u + gws[lvl, i] * w[j]
            for i2 in range(n):
                acc += phis[lvl, i, i2] * x[i2]
            scratch[i] = acc
        for i in range(n):
            x[i] = scratch[i]
        s = target + (s - target) * decay


__all__ = ["limited", "advance", "state_feedback_blocks", "lqg_loop", "damper_loop"]

"""The compiled pieces every closed loop shares (numba; imported only by the compiled loops).

``limited`` applies the actuator's rate and force limits to a command (0: no limit), in the order of
:meth:`quartercar.simulation.ActuatorLimits.apply`; ``advance`` steps the plant over control period
``k`` with the commands held in it (``u_(k-q-1)`` for the delay remainder, then ``u_(k-q)``).
"""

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


__all__ = ["limited", "advance"]

"""Wheelbase preview: the rear wheels' road read at the front, fed forward by the optimal preview LQR of the sampled
loop (``docs/model.md``, "Wheelbase preview"; Hać, Vehicle System Dynamics 21, 1992; Youn and Hać, 1995).

The rear wheels ride their tracks ``tau = L / v`` after the front ones. At the control instant ``t_k`` the front road
measured over the past ``tau`` is the rear's over the next ``tau``; the command ``u_k`` acts from ``t_k + d`` (the
loop's delay), so ``round((tau - d) / T)`` periods of it lie ahead. The front road is read as its mean velocity over
each period (its height's change over the period over ``T``): a point sample of a road's velocity would fold its whole
band into the control rate's (N times the period mean's variance at N plant steps a period), and the law would feed that
forward. The mean over ``[t_(k-1), t_k)`` is the rear's over the period that starts ``tau - T`` later: the command of
``t_k`` takes it ``ell = round((tau - d) / T) - 1`` periods on. For the discrete plant ``x_(k+1) = Phi x_k + Gamma u_k +
E r_k`` (``E`` the rear roads' columns over one period, ``r_k`` their velocities) with the stage cost ``x'Qx + 2 x'N u +
u'R u`` and ``r`` known ``J`` periods ahead (unknown beyond: white, of zero mean), the optimal law is (the
certainty-equivalent tracking solution of the Riccati equation)

.. math:: u_k = -K x_k - \\sum_{j=0}^{J-1} K_j r_{k+j}, \\quad
          K_j = (R + \\Gamma' P \\Gamma)^{-1} \\Gamma' (\\Phi - \\Gamma K)'^{\\,j} P E,

``K`` and ``P`` the discrete LQR's. The delay line the preview needs (``ell`` samples of the two front roads: 284
at 20 m/s and 1 kHz) is a structured FIR in the law (:class:`~quartercar.control.car_law.CarLaw`'s taps), never a
dense state, so the exact analysis costs what the LQR's does. Through the loop's delay the law predicts the state at
``t_k + d`` from the commands still pending (:func:`_predictor`), so that the design's grid is the one the commands
act on. With ``J = 0`` (no preview time) and no delay the law is the discrete LQR itself (tested), and with the
ideal road no preview worsens the cost it optimises (tested).

``preview = "ideal"`` reads the front road as it is (its mean over each period: an upper bound). ``"estimated"``
reads what can be built: the front corners' sensors with their noise (:data:`FRONT_SENSORS`), through a steady-state
Kalman filter of the car (the roads white, as the LQG's filter takes them), whose innovation ``nu_k`` gives the
front roads' mean over the last period, ``E[w_bar_(k-1) | nu_k] = E[w_bar nu'] S^-1 nu_k``: the estimate one period
late, as the ideal signal is.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..errors import ParameterWarning
from ..model.statespace import Model
from .car_law import CarLaw
from .lqr import discretize_cost, dlqr

__all__ = ["preview_gains", "preview_periods", "car_preview_law"]

#: The front wheels' roads in the car's order (fl, fr, rl, rr), and the rear wheels' that follow them.
FRONT, REAR = (0, 1), (2, 3)


def preview_gains(
    phi: np.ndarray, gamma: np.ndarray, gain: np.ndarray, riccati: np.ndarray, r_d: np.ndarray, E: np.ndarray, count
) -> np.ndarray:
    """``K_j``, ``j = 0 .. count - 1`` (the module docstring), ``(count, m, r)``: ``(R + Gamma' P Gamma)^-1 Gamma'
    (Phi - Gamma K)'^j P E``."""
    solve = np.linalg.solve(r_d + gamma.T @ riccati @ gamma, gamma.T)
    closed = (phi - gamma @ gain).T
    v = riccati @ E
    out = np.empty((count, gamma.shape[1], E.shape[1]))
    for j in range(count):
        out[j] = solve @ v
        v = closed @ v
    return out


def preview_periods(wheelbase_m: float, speed_mps: float, period_s: float, delay_s: float, horizon_s) -> tuple:
    """``(ell, J)``: the periods from the front road's mean to the rear command's, ``round((L / v - d) / T) - 1``,
    and the periods previewed, all of them (``ell + 1``) or those of ``horizon_s`` (``floor(horizon / T)``); ``J =
    0`` when the loop's delay leaves no period of the wheelbase's."""
    ell = int(round((wheelbase_m / speed_mps - delay_s) / period_s)) - 1
    if ell < 0:
        return ell, 0
    count = ell + 1 if horizon_s is None else min(ell + 1, int(math.floor(horizon_s / period_s + 1e-9)))
    return ell, count


#: The sensors an estimated preview reads: the front corners' (both front domes' body accelerometers, the front
#: wheels' accelerometers and deflection sensors).
FRONT_SENSORS = tuple(f"{c}_{s}" for s in ("body_acc", "wheel_acc", "susp_defl") for c in ("fl", "fr"))


def car_preview_law(
    plant: Model, model: Model, objective, loop, wheelbase_m: float, speed_mps: float, spec, velocity_psd: float
) -> CarLaw:
    """The preview LQR of ``[controller]`` ``spec`` on ``plant`` as a :class:`CarLaw`: designed on ``model`` (the plant,
    or without its actuators) with its ``objective`` ``(Q, R, N)`` at ``loop``'s period, its feedback on the plant's
    states (noiseless, as the LQR's) through the predictor of the loop's delay. The preview signal is the two front
    roads' mean velocities over the period before the sample, as they are (``ideal``) or estimated from the front
    corners' sensors with their noise (``estimated``, :data:`FRONT_SENSORS`; the road taken as white at
    ``velocity_psd`` [m^2/s^2/Hz])."""
    from ..engine.lifted import discretize

    T = loop.control_period_s
    Q, R, N = objective
    phi, gamma, q_d, r_d, n_d = discretize_cost(model.A, model.B_u, Q, R, N, T)
    gain, riccati = dlqr(phi, gamma, q_d, r_d, n_d)
    E = discretize(model.A, model.B_w, T)[1][:, list(REAR)]
    ell, count = preview_periods(wheelbase_m, speed_mps, T, loop.delay_s, spec.horizon_s)
    if count == 0 and spec.horizon_s != 0.0:  # asked for preview, and the delay leaves none
        warnings.warn(
            f"lqr-preview: the loop's delay {loop.delay_s * 1e3:g} ms leaves no control period of the wheelbase's "
            f"{wheelbase_m / speed_mps * 1e3:.4g} ms at {speed_mps:g} m/s: the law is the discrete LQR without preview",
            ParameterWarning,
            stacklevel=2,
        )
    ahead = preview_gains(phi, gamma, gain, riccati, r_d, E, count)  # K_j on r_(k+j): the front road ell - j ago
    n, m = plant.n_states, gamma.shape[1]
    on_plant = np.zeros((m, n))
    for j, name in enumerate(model.state_names):
        on_plant[:, plant.state_names.index(name)] = gain[:, j]
    estimated = spec.preview == "estimated"
    q = int(math.floor(loop.delay_s / T + 1e-9))
    slots = q + 2  # the commands remembered: u_(k-1) .. u_(k-q-2) (the predictor's and the filter's)
    on_x, on_history = _predictor(plant, T, loop.delay_s, slots)
    if estimated:
        phi_p, g_old, g_new, C_y, D_y, M, G_w, sigma = _front_sensors(plant, spec, velocity_psd, loop)
        rows, feed, noise, roads, read = C_y, D_y, sigma, None, FRONT_SENSORS
    else:  # the front roads' means over the period, as they are
        rows, feed, noise, read = np.zeros((2, n)), np.zeros((2, m)), np.zeros(2), ("fl_road_vel", "fr_road_vel")
        roads = np.zeros((2, plant.B_w.shape[1]))
        roads[0, FRONT[0]] = roads[1, FRONT[1]] = 1.0
    n_e, n_y = (n if estimated else 0), len(rows)  # the filter's estimate x^_(k-1) leads the law's state
    states, dim = n_e + slots * m, n_e + slots * m + n + n_y
    basis = np.eye(dim)
    history = basis[n_e:states].reshape(slots, m, dim)  # history[i]: u_(k-1-i)
    x, y = basis[states : states + n], basis[states + n :]
    signal, new_estimate = y, basis[:0]  # p_k: the front roads' means (ideal: the measurement itself)
    if estimated:
        prior = phi_p @ basis[:n] + g_old @ history[q + 1] + g_new @ history[q]
        innovation = y - C_y @ prior - D_y @ history[q]
        signal = G_w @ innovation  # the front roads' means over the last period, estimated
        new_estimate = prior + M @ innovation
    u = -on_plant @ (on_x @ x + np.tensordot(on_history, history, axes=([1, 2], [0, 1])))
    taps = np.zeros((max(ell, 0), m, 2))
    for j in range(count):
        lag = ell - j
        if lag == 0:
            u = u - ahead[j] @ signal
        else:
            taps[lag - 1] = -ahead[j]
    new_state = np.vstack([new_estimate, np.zeros((m, dim)), *history[:-1]])  # u_k enters the first slot (E_c)
    remembered = np.zeros((states, m))
    remembered[n_e : n_e + m] = np.eye(m)
    measured, feed = np.vstack([np.eye(n), rows]), np.vstack([np.zeros((n, m)), feed])
    noise = np.concatenate([np.zeros(n), noise])
    if roads is not None:
        roads = np.vstack([np.zeros((n, roads.shape[1])), roads])
    names = (*plant.state_names, *read)
    return CarLaw(
        new_state[:, :states],
        new_state[:, states:],
        u[:, :states],
        u[:, states:],
        measured,
        feed,
        noise,
        names,
        roads,
        (signal[:, :states], signal[:, states:], taps) if taps.size else None,
        remembered,
    )


def _front_sensors(plant: Model, spec, velocity_psd: float, loop):
    """The estimated preview's filter on :data:`FRONT_SENSORS`: ``(Phi, G_old, G_new, C_y, D_y, M, G_w, sigma)``,
    the plant's period map with the delay's split of the commands (:mod:`quartercar.control.lqg`), the sensors'
    rows, the Kalman gain and the front roads' one-period-lag estimate ``G_w = E[w_bar nu'] S^-1`` from the
    innovation ``nu_k`` (``E[w_bar w~'] = G_w / (2 T) Gamma_w'``: the period mean's share in the road's process
    noise), the sensors' noise RMS."""
    from ..engine.lifted import discretize
    from .car_lqg import car_sensor_rows
    from .lqg import kalman_prior, road_process_noise

    T, n = loop.control_period_s, plant.n_states
    B_u = plant.B_u.reshape(n, -1)
    q = int(math.floor(loop.delay_s / T + 1e-9))
    phi_p, gamma_p = discretize(plant.A, B_u, T)
    g_new = discretize(plant.A, B_u, T - max(loop.delay_s - q * T, 0.0))[1]
    C_y, D_y, defaults = car_sensor_rows(plant, FRONT_SENSORS)
    sigma = spec.noise_scale * defaults
    V = np.diag(np.maximum(sigma, 1e-3 * defaults) ** 2)
    P = kalman_prior(phi_p, C_y, road_process_noise(plant, T, velocity_psd), V)
    S = C_y @ P @ C_y.T + V
    M = np.linalg.solve(S, C_y @ P).T
    front = discretize(plant.A, plant.B_w.reshape(n, -1), T)[1][:, list(FRONT)]
    G_w = np.linalg.solve(S, C_y @ front).T * velocity_psd / (2 * T)
    return phi_p, gamma_p - g_new, g_new, C_y, D_y, M, G_w, sigma


def _predictor(plant: Model, period_s: float, delay_s: float, slots: int) -> tuple[np.ndarray, np.ndarray]:
    """``(P_x, P_u)``: the state at ``t_k + d``, when the command of ``t_k`` takes over, from ``x(t_k)`` and the
    commands remembered ``[u_(k-1), ..., u_(k-slots)]`` (``d = q T + r``: ``u_(k-q-1)`` holds for ``r``, then
    ``u_(k-q)`` .. ``u_(k-1)`` a period each), the road's mean over it being zero; ``P_u`` is ``(n, slots, m)``. The
    LQR on it is the optimal law of the delayed loop on the grid ``t_k + d`` (no delay: ``P_x = I``)."""
    from ..engine.lifted import discretize

    n = plant.n_states
    B_u = plant.B_u.reshape(n, -1)
    q = int(math.floor(delay_s / period_s + 1e-9))
    r = max(delay_s - q * period_s, 0.0)
    phi_r, gamma_r = discretize(plant.A, B_u, r)
    phi_t, gamma_t = discretize(plant.A, B_u, period_s)
    on_x, on_history = phi_r, np.zeros((n, slots, B_u.shape[1]))
    on_history[:, q] = gamma_r
    for j in range(1, q + 1):
        on_x, on_history = phi_t @ on_x, np.einsum("ij,jsm->ism", phi_t, on_history)
        on_history[:, q - j] += gamma_t
    return on_x, on_history

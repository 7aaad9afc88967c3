"""The car's LQG on a production sensor set: a steady-state Kalman filter of the whole car from its ECS's sensors,
and the discrete LQR of the four corners' unified objectives on its estimate (``docs/model.md``, "ECS on the whole
car").

The sensors. A corner's sensor name on the car stands for that sensor at every corner (``wheel_acc``: the four
``*_wheel_acc``), but ``body_acc`` and ``body_vel`` for the ECS's three body accelerometers, which production CDC
systems place on the strut domes front left, front right and rear left (:data:`BODY_ACCELEROMETERS`): three
points that are not on one line see the body's heave, pitch and roll. ``susp_defl_body`` is a height sensor (the
body's point above the corner to its hub). A corner's prefix names one sensor (``rr_body_acc``). The default
sensors of ``[controller] kind = "lqg"``, ``body_acc, wheel_acc, susp_defl``, are then the production set: three
body accelerometers, four wheel accelerometers and four deflection sensors, each with its default noise. The
sensor ``state`` alone is every state without noise: the full-state LQR (a dynamic law with the band weight).

The filter and the law are the corner's (:mod:`quartercar.control.lqg`) with four commands: the plant as the loop
runs it, the delay's whole periods ``q`` and remainder through ``G_old`` and ``G_new``, the current estimator
``x^_k = x-_k + M (y_k - C x-_k - D u_(k-q-1))``, the law ``u_k = -K x^_(k+q|k)`` on the prediction through the
pending commands. The filter takes each wheel's road velocity as independent white noise at the road's intensity:
it does not know the tracks' coherence or the wheelbase's delay (estimating the rear road from the front is
preview's, not the filter's). The band weight (``hf_weight``) weighs each corner's band-passed ``*_body_acc``, each
through its own copy of the weighting filter, whose states the estimate carries. With one actuator it is the
corner's LQG, matrix for matrix (tested).
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, unknown_name_error
from ..model.car import CORNERS
from ..model.statespace import Model
from .car_law import CarLaw
from .lqg import check_observable, kalman_gain
from .lqr import discretize_cost, dlqr
from .sensors import DEFAULT_NOISE_RMS

__all__ = ["BODY_ACCELEROMETERS", "car_sensor_names", "car_sensor_rows", "lqg_law", "car_lqg_law"]

#: The strut domes that carry the ECS's three body accelerometers (ZF CDC's layout: both front domes, one rear).
BODY_ACCELEROMETERS = ("fl", "fr", "rl")
#: The sensors that stand for the body's three accelerometers rather than one per corner.
_BODY = ("body_acc", "body_vel")


def car_sensor_names(sensors) -> tuple[str, ...]:
    """The car's sensors named per corner (the module docstring): ``("body_acc", "wheel_acc")`` is ``fl_body_acc,
    fr_body_acc, rl_body_acc, fl_wheel_acc, ..., rr_wheel_acc``; each once, in the order given."""
    if tuple(sensors) == ("state",):
        return ("state",)
    names: list[str] = []
    for sensor in sensors:
        if sensor[:2] in CORNERS and sensor[2:3] == "_":
            each = [sensor]
        elif sensor in _BODY:
            each = [f"{c}_{sensor}" for c in BODY_ACCELEROMETERS]
        else:
            each = [f"{c}_{sensor}" for c in CORNERS]
        names += [name for name in each if name not in names]
    return tuple(names)


def car_sensor_rows(plant: Model, names) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(C, D, sigma)`` of the car's sensors ``names`` (per corner, :func:`car_sensor_names`): ``y = C x + D u``
    on ``plant``'s states and four forces, and each one's default noise RMS per sample [SI].

    Raises
    ------
    InputError
        For a name that is no corner's sensor, or a sensor the road reaches directly.
    """
    if tuple(names) == ("state",):  # every state without noise: the full-state LQR (a dynamic law when weighted)
        n, m = plant.n_states, plant.B_u.reshape(plant.n_states, -1).shape[1]
        return np.eye(n), np.zeros((n, m)), np.zeros(n)
    allowed = tuple(s for s in DEFAULT_NOISE_RMS)
    rows, feed, sigma = [], [], []
    for name in names:
        base = name[3:]
        if base not in DEFAULT_NOISE_RMS:
            choices = [f"{c}_{s}" for c in CORNERS for s in allowed]
            raise unknown_name_error("sensor of the car", name, choices)
        i = plant.output_names.index(name)
        if np.any(np.asarray(plant.D_w)[i] != 0):
            raise InputError(f"the sensor '{name}' feels the road directly; the car's LQG samples states and forces")
        rows.append(plant.C[i])
        feed.append(plant.D_u[i])
        sigma.append(DEFAULT_NOISE_RMS[base])
    return np.array(rows), np.array(feed), np.array(sigma)


def lqg_law(
    plant: Model,
    objective: tuple[np.ndarray, np.ndarray, np.ndarray],
    sensors: tuple[np.ndarray, np.ndarray, np.ndarray],
    noise_scale: float,
    velocity_psd: float,
    period_s: float,
    delay_s: float,
    names=(),
    weighting: tuple | None = None,
) -> CarLaw:
    """The LQG of ``plant`` (any number of forces and roads) as a :class:`CarLaw`.

    Parameters
    ----------
    plant : Model
        The plant as the loop runs it (with its actuators).
    objective : (Q, R, N)
        The continuous cost on its states and forces, sampled exactly at ``period_s`` for the discrete LQR.
    sensors : (C, D, sigma)
        The measured rows on the plant's states and forces, each sensor's default noise RMS per sample; ``sigma``
        all zero with ``C = I``: every state without noise (the full-state LQR, a dynamic law when weighted).
    noise_scale : float
        The samples' noise, times the defaults (the filter is designed for at least 1e-3 of them: a noiseless
        sensor's Riccati equation is singular).
    velocity_psd : float
        Each road velocity's one-sided PSD [m^2/s^2/Hz], the filter's process noise.
    period_s, delay_s : float
        The control period and the loop's delay [s].
    names : sequence of str
        The sensors' names.
    weighting : (hf_weight, band_hz, outputs), optional
        The full-band design (:func:`~quartercar.control.bandweight.band_weighted_objective`): its filters' states
        follow the plant's in the design and the estimate (the sensors do not see them; their modes are stable).

    Notes
    -----
    The law's state is ``[x^_(k-1), u_(k-1), ..., u_(k-q-2)]``; every step of the filter and the predictor is linear
    in ``[state, y_k]``, and the maps are built by applying those steps to the identity (as
    :func:`~quartercar.control.discrete.from_lqg` builds the corner's).
    """
    from ..engine.lifted import discretize
    from .bandweight import band_weighted_objective
    from .lqg import _process_noise

    Q, R, N = objective
    T, n = period_s, plant.n_states
    m = plant.B_u.reshape(n, -1).shape[1]
    C_x, D, defaults = sensors
    D = np.reshape(D, (C_x.shape[0], m))
    if not np.any(R):
        R = R + 1e-9 * np.eye(m)  # the forces reach the cost only through a state (an actuator's lag): the corner's
    A, B_u, B_w, Q, R, N = (
        band_weighted_objective(plant, Q, R, N, *weighting) if weighting else (plant.A, plant.B_u, plant.B_w, Q, R, N)
    )
    B_u = B_u.reshape(A.shape[0], m)
    n_e = A.shape[0]  # the estimate: the plant's states, then the weighting filters'
    phi, gamma, q_d, r_d, n_d = discretize_cost(A, B_u, Q, R, N, T)
    K = dlqr(phi, gamma, q_d, r_d, n_d)[0]
    q = int(np.floor(delay_s / T + 1e-9))  # whole periods of delay
    g_new = discretize(A, B_u, T - max(delay_s - q * T, 0.0))[1]
    g_old = gamma - g_new
    C = np.hstack([C_x, np.zeros((C_x.shape[0], n_e - n))])
    sigma = noise_scale * defaults
    if not np.any(defaults):  # every state, noiseless: the estimate's plant part is the sample itself
        M = np.vstack([np.eye(n), np.zeros((n_e - n, n))])
    else:
        check_observable(phi[:n, :n], C_x, plant.state_names)
        V = np.diag(np.maximum(sigma, 1e-3 * defaults) ** 2)
        M = kalman_gain(phi, C, _process_noise(A, B_w, T, velocity_psd), V)

    L = q + 2  # remembered commands u_(k-1) .. u_(k-q-2)
    n_m = C_x.shape[0]
    dim = n_e + L * m + n_m
    basis = np.eye(dim)
    estimate, y = basis[:n_e], basis[n_e + L * m :]

    def h(i: int) -> np.ndarray:  # u_(k-i), i = 1 .. L, as rows over [state, y]
        return basis[n_e + (i - 1) * m : n_e + i * m]

    held = h(q + 1)
    prior = phi @ estimate + g_old @ h(q + 2) + g_new @ held
    update = prior + M @ (y - C @ prior - D @ held)
    predicted = update
    for j in range(q):  # through the periods the delay still holds: u_(k-q+j-1), u_(k-q+j)
        predicted = phi @ predicted + g_old @ h(q - j + 1) + g_new @ h(q - j)
    u = -K @ predicted
    new_state = np.vstack([update, u, *(h(i) for i in range(1, L))])
    states = n_e + L * m
    return CarLaw(
        new_state[:, :states],
        new_state[:, states:],
        u[:, :states],
        u[:, states:],
        C_x,
        D,
        sigma,
        tuple(names),
    )


def car_lqg_law(plant: Model, spec, velocity_psd: float, loop) -> CarLaw:
    """The car's LQG of ``[controller]`` ``spec`` (its sensors, weights, noise and band weight) at ``loop``'s rate
    and delay; the band weight on each corner's ``*_body_acc`` (:func:`~quartercar.control.bandweight.
    band_weighted_objective`)."""
    from .car import car_unified_objective

    names = car_sensor_names(spec.sensors)
    objective = car_unified_objective(plant, spec.lqr_weights())
    rows = car_sensor_rows(plant, names)
    weighting = (spec.hf_weight, spec.hf_band_hz, tuple(f"{c}_body_acc" for c in CORNERS)) if spec.hf_weight else None
    T = loop.control_period_s
    return lqg_law(plant, objective, rows, spec.noise_scale, velocity_psd, T, loop.delay_s, names, weighting)

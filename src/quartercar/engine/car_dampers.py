"""The whole car with four controllable dampers, in time (``docs/model.md``, "Semi-active dampers on the car").

Each corner's damper is its axle's set's damper at ``c_min`` in the plant, and the rest of its coefficient, ``c -
c_min``, a residual force ``u = -(c - c_min) v`` through the corner's force input, which acts at the damper's own
nodes (as the corner's damper loop does, :mod:`quartercar.engine.damper`). ``v``, the damper's extension rate,
depends on ``u`` where the damper sits on the massless top-mount node (HFM-RB): ``v = c_v x + d_v u`` is solved with
``u`` in it at every plant step, ``u = -(c - c_min) c_v x / (1 + (c - c_min) d_v)``, never explicitly. The force is
then held over the step, ``x <- Phi x + Gamma [u, w]``: first order in the step (tested: the loop with a fixed
coefficient converges to the exact linear car at that coefficient, its error halving with the step).

At each control instant a law requests each damper's coefficient: a corner's skyhook, groundhook or hybrid from that
corner's own velocities (``c* = (alpha c_sky v_s - (1 - alpha) c_ground v_h) / v``), or the car's modal skyhook from
the body's heave, pitch and roll velocities (:func:`modal_requests`). The request is clipped to ``[c_min, c_max]``
(a negative one, a force the damper cannot give, becomes ``c_min``), set to the nearest level (``stepped``), kept
(``continuous``) or made ``c_min`` / ``c_max`` (``on-off``), and applies from the loop's delay later; the valve follows
it as a first-order lag, the damper seeing the valve's mean over each step (the corner's valve).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg
from numba import njit

from ..errors import InputError
from ..model.statespace import Model
from .car import BLOCK

__all__ = ["CarDamperLaw", "run_car_dampers", "modal_distribution"]

#: How a request reaches the valve (the corner's :data:`quartercar.engine.damper.COMMAND_MODES`).
MODES = {"stepped": 0, "continuous": 1, "on-off": 2}


def modal_distribution(positions) -> np.ndarray:
    """``G^+`` ``(4, 3)``: the corners' forces of least norm that make a heave force, a pitch moment and a roll moment
    (``G = [[1, 1, 1, 1], [x_i], [y_i]]``, the corners at ``(x_i, y_i)``: forward and left of the centre of gravity)."""
    G = np.array([[1.0] * len(positions), [x for x, _ in positions], [y for _, y in positions]])
    return np.linalg.pinv(G)


class CarDamperLaw:
    """What requests the four dampers' coefficients at each control instant.

    Attributes
    ----------
    kind : str
        ``"corner"`` (skyhook / groundhook / hybrid at each corner) or ``"modal"``.
    alpha, c_sky, c_ground : float
        The corner law's share and references [N s/m].
    modal_gains : (3,) ndarray
        ``c_heave`` [N s/m], ``c_pitch``, ``c_roll`` [N m s/rad].
    accelerometers : (3, 2) ndarray or None
        The body accelerometers' places ``(x, y)`` [m] whose leaky integrals give the body's velocities; None: the
        body's velocities as they are.
    leak_hz : float
        The integrators' corner [Hz] (``v <- exp(-2 pi f T) v + T a``).
    noise_rms : float
        Each accelerometer's noise per sample [m/s^2].
    """

    def __init__(self, kind, alpha=1.0, c_sky=3000.0, c_ground=1500.0, modal_gains=(0.0, 0.0, 0.0),
                 accelerometers=None, leak_hz=0.1, noise_rms=0.0):  # fmt: skip
        self.kind, self.alpha, self.c_sky, self.c_ground = kind, alpha, c_sky, c_ground
        self.modal_gains = np.asarray(modal_gains, dtype=float)
        self.accelerometers = None if accelerometers is None else np.asarray(accelerometers, dtype=float)
        self.leak_hz, self.noise_rms = leak_hz, noise_rms


@njit(cache=True)
def _loop(  # pragma: no cover - compiled
    phi, gamma, rows, feed, law, modal, N, shift, start, valve_law, limits, noise, w, carry, targets, states, inputs
):
    """Plant steps ``start ..`` of the loop (the module docstring). ``rows`` ``(15, n)`` and ``feed`` ``(15, 4)``: the
    four dampers' rates, the corners' body and hub velocities, then the three accelerometers (or the body's
    heave, pitch and roll velocities, ``feed`` zero); ``law = [kind (0 corner, 1 modal, 2 modal from the
    accelerometers), alpha, c_sky, c_ground, the integrators' decay, T]``; ``modal = G^+ diag(gains) P^-1`` ``(4,
    3)`` (``P``: the velocities from the three points', identity for the body's own); ``valve_law = [decay,
    mean]`` per step; ``limits = [c_min, c_max, levels, mode, the plant's coefficient]``; ``carry = (x, u, valve,
    target, integral)`` from one block of steps to the next."""
    n = phi.shape[0]
    x, u, valve, target, integral = carry
    new, request = np.empty(n), np.zeros(4)
    c_min, c_max, levels, mode = limits[0], limits[1], int(limits[2]), int(limits[3])
    spacing = (c_max - c_min) / (levels - 1) if levels > 1 and c_max > c_min else 0.0
    for b in range(w.shape[0]):
        j = start + b
        if j % N == 0:
            k = j // N
            sample = rows @ x + feed @ u
            if law[0] == 0.0:
                for i in range(4):
                    request[i] = law[1] * law[2] * sample[4 + i] - (1.0 - law[1]) * law[3] * sample[8 + i]
            else:
                velocities = sample[12:15].copy()
                if law[0] == 2.0:  # the accelerometers' leaky integrals
                    for i in range(3):
                        integral[i] = law[4] * integral[i] + (sample[12 + i] + noise[k, i]) * law[5]
                    velocities = integral.copy()
                request = modal @ velocities  # less the force on the body each damper is to give (as c_sky v_s)
            for i in range(4):
                v = sample[i]
                c = min(max(request[i] / v if v != 0.0 else c_min, c_min), c_max)
                if mode == 0 and spacing > 0.0:
                    c = c_min + spacing * np.floor((c - c_min) / spacing + 0.5)
                elif mode == 2:
                    c = c_max if c > c_min else c_min
                targets[k, i] = c
        if j >= shift:
            target[:] = targets[(j - shift) // N]
        for i in range(4):
            if valve_law[0] == 0.0:
                valve[i] = target[i]
            extra = target[i] + (valve[i] - target[i]) * valve_law[1] - limits[4]  # the valve's mean over the step
            rate = 0.0
            for m in range(n):
                rate += rows[i, m] * x[m]
            u[i] = -extra * rate / (1.0 + extra * feed[i, i])
            valve[i] = target[i] + (valve[i] - target[i]) * valve_law[0]
        inputs[b, :4] = u
        inputs[b, 4:] = w[b]
        states[b] = x
        for m in range(n):
            total = 0.0
            for m2 in range(n):
                total += phi[m, m2] * x[m2]
            for m2 in range(inputs.shape[1]):
                total += gamma[m, m2] * inputs[b, m2]
            new[m] = total
        x[:] = new


def run_car_dampers(
    model: Model,
    roads: np.ndarray,
    step_s: float,
    outputs,
    law: CarDamperLaw,
    damper,
    loop,
    positions,
    seed: int = 2,
    reference: float | None = None,
) -> dict[str, np.ndarray]:
    """``outputs`` of the car ``model`` (its dampers at ``reference`` [N s/m], default ``damper.c_min``; no actuator
    dynamics) per plant step from rest under the road velocities ``roads`` ``(steps, 4)`` with the four controllable
    dampers of ``damper`` (a :class:`~quartercar.specs.controllers.DamperSpec`: range, levels, valve, command) and
    ``law``, at ``loop``'s rate and delay; ``positions``: the corners' ``(x, y)`` [m]; the accelerometers' noise drawn
    from ``seed``."""
    from ..model.car import CORNERS

    names = [f"{c}_{what}" for what in ("damper_vel", "body_vel", "hub_vel") for c in CORNERS]
    if law.kind == "modal" and law.accelerometers is not None:
        body = [model.output_names.index(n) for n in ("heave_acc", "pitch_acc", "roll_acc")]
        points = np.column_stack([np.ones(3), law.accelerometers])  # a point's acceleration on heave, pitch, roll
        sensed = (points @ model.C[body], points @ model.D_u[body])
        kind, to_body = 2.0, np.linalg.inv(points)
    else:
        body = [model.state_names.index(n) for n in ("body_vel", "pitch_vel", "roll_vel")]
        sensed = (np.eye(model.n_states)[body], np.zeros((3, 4)))
        kind, to_body = (1.0 if law.kind == "modal" else 0.0), np.eye(3)
    index = [model.output_names.index(n) for n in names]
    rows = np.vstack([model.C[index], sensed[0]])
    feed = np.vstack([model.D_u[index], sensed[1]])
    rates = feed[:4]
    if np.any(rates - np.diag(np.diag(rates))):
        raise InputError("a corner's damper rate feels another corner's force directly: not a car this loop runs")
    T = loop.control_period_s
    modal = modal_distribution(positions) @ np.diag(law.modal_gains) @ to_body
    law_row = np.array([kind, law.alpha, law.c_sky, law.c_ground, math.exp(-2 * math.pi * law.leak_hz * T), T])
    n, m = model.n_states, 4 + roads.shape[1]
    block = np.zeros((n + m, n + m))
    block[:n, :n], block[:n, n:] = model.A, np.column_stack([model.B_u, model.B_w])
    exponential = scipy.linalg.expm(block * step_s)
    phi, gamma = np.ascontiguousarray(exponential[:n, :n]), np.ascontiguousarray(exponential[:n, n:])
    tau = damper.valve_time_constant_s
    decay = math.exp(-step_s / tau) if tau > 0 else 0.0
    mean = tau / step_s * (1.0 - decay) if tau > 0 else 0.0
    base = damper.c_min if reference is None else reference
    limits = np.array([damper.c_min, damper.c_max, float(damper.levels), float(MODES[damper.command]), base])
    total, N = roads.shape[0], loop.steps_per_period
    periods = total // N + 1
    noise = np.random.default_rng(seed).standard_normal((periods, 3)) * law.noise_rms
    targets = np.full((periods, 4), float(damper.c_min))
    carry = (np.zeros(n), np.zeros(4), np.full(4, float(damper.c_min)), np.full(4, float(damper.c_min)), np.zeros(3))
    index = [model.output_names.index(name) for name in outputs]
    c, d = model.C[index], np.column_stack([model.D_u, model.D_w])[index]
    for row, name in enumerate(outputs):  # a damper's force: the plant's at the reference and the rest, -u
        if name.endswith("_damper_force"):
            d[row, CORNERS.index(name[:2])] -= 1.0
    states, inputs = np.empty((min(BLOCK, total), n)), np.empty((min(BLOCK, total), m))
    out = np.empty((len(index), total))
    fixed = (phi, gamma, rows, feed, law_row, modal, N, loop.delay_steps)
    for start in range(0, total, BLOCK):
        w = np.ascontiguousarray(roads[start : start + BLOCK])
        k = w.shape[0]
        _loop(*fixed, start, np.array([decay, mean]), limits, noise, w, carry, targets, states[:k], inputs[:k])
        if not np.all(np.abs(carry[0]) < 1e12):
            raise InputError("the car's damper loop diverged: state magnitude above 1e12 (an unstable plant step)")
        out[:, start : start + k] = c @ states[:k].T + d @ inputs[:k].T
    return dict(zip(outputs, out))

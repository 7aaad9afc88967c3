"""The LQR of the whole car (``docs/model.md``, "The whole car"): four actuators and one cost, the sum of the four
corners' unified objectives (each corner's body acceleration, travel, tire deflection and velocities at its
strut top, with the quarter car's weights), so that on a decoupled car it is the quarter car's LQR at each
corner."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..model.car import CORNERS
from ..model.statespace import Model
from ..specs.controllers import DEFAULT_WEIGHTS, LqrWeights
from .lqr import lqr_gain

__all__ = ["FREE_DIRECTION", "car_unified_objective", "design_car_lqr", "car_closed_loop"]

#: A direction of the four forces whose weight is below this share of the largest is one no output weighs (the warp).
FREE_DIRECTION = 1e-6


def car_unified_objective(model: Model, weights: LqrWeights = DEFAULT_WEIGHTS, body_weights=None):
    """``(Q, R, N)`` on the car's states and four forces: the sum over corners of each one's unified objective, and
    with ``body_weights`` ``(w_heave, w_pitch, w_roll)`` the body's heave, pitch and roll accelerations
    (``heave_acc`` [m/s^2], ``pitch_acc``, ``roll_acc`` [rad/s^2]: weights [-], [m^2], [m^2]); ``R =
    command_weight I`` plus the outputs' feedthrough of the forces."""
    n, m = model.n_states, model.B_u.shape[1]
    Q, N, R = np.zeros((n, n)), np.zeros((n, m)), weights.command_weight * np.eye(m)
    terms = [(f"{corner}_{name}", w) for corner in CORNERS for name, w in weights.output_weights().items()]
    terms += list(zip(("heave_acc", "pitch_acc", "roll_acc"), body_weights or ()))
    for name, w in terms:
        i = model.output_names.index(name)
        c, d_u = model.C[i], np.asarray(model.D_u[i], dtype=float)
        Q += w * np.outer(c, c)
        N += w * np.outer(c, d_u)
        R += w * np.outer(d_u, d_u)
    # The body's three accelerations cannot see a warp of the four forces (+ - - +): the corners' objectives leave it
    # free (its weight is command_weight alone), and a nearly free warp takes gains that only a continuous loop
    # survives (a pole at 4 kHz on the C-class car: a digital loop at 1 kHz is unstable). It is weighed as the forces'
    # heave direction (1, 1, 1, 1) / 2 is, which on the decoupled car is the quarter car's own weight of its force,
    # (16 w_acc / m^2 + command_weight) per corner; the decoupled car's symmetric response does not see it. The forces
    # are the inputs (their weight is R) or, with actuator dynamics, states (their weight is Q's block on the states
    # that hold them, T' Q T: the same warp, free but for the regularisation, would take 900 N of 50-500 Hz force).
    rows = np.array([model.C[model.output_names.index(f"{c}_force")] for c in CORNERS])
    held = np.any(rows != 0)  # forces held in actuator states: force = rows @ x
    weight = rows @ Q @ rows.T if held else R
    values, vectors = np.linalg.eigh(weight)
    heave = np.full(m, 1 / np.sqrt(m))
    free = values < FREE_DIRECTION * values.max()
    extra = vectors @ np.diag(np.where(free, float(heave @ weight @ heave) - values, 0.0)) @ vectors.T
    if held:
        return Q + rows.T @ extra @ rows, R, N
    return Q, R + extra, N


def design_car_lqr(model: Model, weights: LqrWeights = DEFAULT_WEIGHTS) -> np.ndarray:
    """The continuous LQR gain ``K`` (4 x states): ``u = -K x``, each row a corner's force."""
    Q, R, N = car_unified_objective(model, weights)
    gain, _ = lqr_gain(model.A, model.B_u, Q, R, N)
    return gain


def car_closed_loop(model: Model, gain: np.ndarray, law: str = "LQR") -> Model:
    """The car with ``u = -K x``: ``A - B_u K``, ``C - D_u K`` (the roads' columns unchanged); ``law`` names it."""
    return replace(
        model,
        A=model.A - model.B_u @ gain,
        C=model.C - model.D_u @ gain,
        B_u=np.zeros_like(model.B_u),
        D_u=np.zeros_like(model.D_u),
        name=f"{model.name} + {law}",
    )

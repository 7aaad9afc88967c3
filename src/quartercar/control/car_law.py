"""The car's digital law: four forces from a discrete state-space system on named measurements.

What the car's exact sampled loop (:mod:`quartercar.analysis.car_sampled`) and its engine
(:mod:`quartercar.engine.car`) run at each control instant ``t_k`` (``docs/model.md``, "ECS on the whole car"):

.. math:: m_k = M_x x(t_k) + M_u u_{held} + \\sigma \\odot \\nu_k, \\quad
          c_k = C_c \\xi_k + D_c m_k, \\quad \\xi_{k+1} = A_c \\xi_k + B_c m_k,

``u_held`` the four forces in force just before the sample (the commands the loop's delay still applies),
``nu_k`` independent unit white noise per sample and ``sigma`` each measurement's noise RMS. It is the corner's
:class:`~quartercar.control.discrete.DiscreteController` with a command per actuator: state feedback ``c_k = -K
x(t_k)`` has no state (``D_c = -K``, ``M_x = I``), the LQG on a sensor set (:mod:`quartercar.control.car_lqg`) has
its estimate and the commands it remembers.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError

__all__ = ["CarLaw", "state_feedback_law", "as_law"]


@dataclass(frozen=True)
class CarLaw:
    """``c_k = C_c xi_k + D_c m_k``, ``xi_{k+1} = A_c xi_k + B_c m_k`` on ``m_k = M_x x + M_u u_held + sigma nu``.

    Attributes
    ----------
    A, B, C, D : ndarray
        ``(n_c, n_c)``, ``(n_c, n_m)``, ``(n_u, n_c)``, ``(n_u, n_m)``: the law's state-space matrices.
    measured_states : ndarray, shape (n_m, n)
        ``M_x`` on the plant's states.
    measured_command : ndarray, shape (n_m, n_u)
        ``M_u``: the held forces' direct effect on each measurement (an accelerometer on the body feels them).
    noise_rms : ndarray, shape (n_m,)
        ``sigma``: each measurement's white noise per sample [its unit].
    measurements : tuple of str
        The measurements' names (the sensors, or the states of state feedback).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    measured_states: np.ndarray
    measured_command: np.ndarray
    noise_rms: np.ndarray
    measurements: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        n_u, n_m = np.shape(self.D)
        n_c = np.shape(self.A)[0]
        n = np.shape(self.measured_states)[1]
        shapes = {
            "A": (np.shape(self.A), (n_c, n_c)),
            "B": (np.shape(self.B), (n_c, n_m)),
            "C": (np.shape(self.C), (n_u, n_c)),
            "measured_states": (np.shape(self.measured_states), (n_m, n)),
            "measured_command": (np.shape(self.measured_command), (n_m, n_u)),
            "noise_rms": (np.shape(self.noise_rms), (n_m,)),
        }
        for name, (got, want) in shapes.items():
            if tuple(got) != want:
                raise InputError(f"CarLaw.{name} has shape {got}, expected {want}")

    @property
    def n_states(self) -> int:
        """``n_c``, the law's own states."""
        return int(np.shape(self.A)[0])

    @property
    def n_commands(self) -> int:
        """``n_u``, the forces it commands."""
        return int(np.shape(self.D)[0])

    def gain(self, z: np.ndarray) -> np.ndarray:
        """The law's transfer ``K(z) = D_c + C_c (z I - A_c)^-1 B_c`` at the control instants' ``z``, ``(F, n_u,
        n_m)``."""
        z = np.asarray(z, dtype=complex)
        if not self.n_states:
            return np.broadcast_to(self.D, (z.size, *self.D.shape)).astype(complex)
        resolvent = z[:, None, None] * np.eye(self.n_states)[None] - self.A[None]
        inputs = np.broadcast_to(self.B, (z.size, *self.B.shape))
        return self.D[None] + self.C[None] @ np.linalg.solve(resolvent, inputs)


def state_feedback_law(gain: np.ndarray, state_names=()) -> CarLaw:
    """``c_k = -K x(t_k)``: no state, every plant state measured without noise."""
    gain = np.atleast_2d(np.asarray(gain, dtype=float))
    m, n = gain.shape
    return CarLaw(
        np.zeros((0, 0)),
        np.zeros((0, n)),
        np.zeros((m, 0)),
        -gain,
        np.eye(n),
        np.zeros((n, m)),
        np.zeros(n),
        tuple(state_names),
    )


def as_law(law) -> CarLaw | None:
    """A :class:`CarLaw` as it is, a gain ``K`` (forces x states) as its state feedback, None as None (no force)."""
    if law is None or isinstance(law, CarLaw):
        return law
    return state_feedback_law(law)

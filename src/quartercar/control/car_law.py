"""The car's digital law: four forces from a discrete state-space system on named measurements.

What the car's exact sampled loop (:mod:`quartercar.analysis.car_sampled`) and its engine
(:mod:`quartercar.engine.car`) run at each control instant ``t_k`` (``docs/model.md``, "ECS on the whole car"):

.. math:: m_k = M_x x(t_k) + M_u u_{held} + M_w \\bar w_k + \\sigma \\odot \\nu_k, \\quad
          c_k = C_c \\xi_k + D_c m_k + \\sum_{i=1}^{L} F_i p_{k-i}, \\quad
          \\xi_{k+1} = A_c \\xi_k + B_c m_k + E_c c_k,

``u_held`` the four forces in force just before the sample (the commands the loop's delay still applies), ``w_k`` the
roads' mean velocities over the period before the sample (their heights' change over it over ``T``: a preview's front
road, measured without aliasing), ``nu_k`` independent unit white noise per sample and ``sigma`` each measurement's
noise RMS; ``E_c`` lets the law's state remember the commands it sent (a predictor through the loop's delay needs
them, delay-line taps and all). The preview signal ``p_k = C_p xi_k + D_p m_k`` passes a delay line whose taps ``F_i``
act on its past ``L`` samples: a structured FIR, so a wheelbase's hundreds of delayed samples never make a dense
state. It is the corner's :class:`~quartercar.control.discrete.DiscreteController` with a command per actuator: state
feedback ``c_k = -K x(t_k)`` has no state (``D_c = -K``, ``M_x = I``), the LQG on a sensor set
(:mod:`quartercar.control.car_lqg`) has its estimate and the commands it remembers, the preview LQR
(:mod:`quartercar.control.car_preview`) its delay line.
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
    measured_roads : ndarray, shape (n_m, W), optional
        ``M_w``: the roads' mean velocities over the period before the sample each measurement reads (None: none).
    preview : (C_p, D_p, taps), optional
        The preview signal's rows ``(n_p, n_c)`` and ``(n_p, n_m)`` and the delay line's taps ``F_1 .. F_L``, ``(L,
        n_u, n_p)`` (None: no preview).
    remembered : ndarray, shape (n_c, n_u), optional
        ``E_c``: the command's share in the law's next state (None: none).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    measured_states: np.ndarray
    measured_command: np.ndarray
    noise_rms: np.ndarray
    measurements: tuple[str, ...] = field(default=())
    measured_roads: np.ndarray | None = None
    preview: tuple | None = None
    remembered: np.ndarray | None = None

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
        if self.measured_roads is not None:
            shapes["measured_roads"] = (np.shape(self.measured_roads), (n_m, np.shape(self.measured_roads)[1]))
        if self.remembered is not None:
            shapes["remembered"] = (np.shape(self.remembered), (n_c, n_u))
        if self.preview is not None:
            c_p, d_p, taps = self.preview
            n_p = np.shape(d_p)[0]
            shapes["preview C_p"] = (np.shape(c_p), (n_p, n_c))
            shapes["preview D_p"] = (np.shape(d_p), (n_p, n_m))
            shapes["preview taps"] = (np.shape(taps), (np.shape(taps)[0], n_u, n_p))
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

    @property
    def open_preview(self) -> bool:
        """True when the preview signal reads the roads alone (no state of the law, no plant state, no force): its
        delay line is then outside the loop and leaves the loop's poles as they are."""
        if self.preview is None:
            return True
        c_p, d_p, _ = self.preview
        feeds = np.hstack([self.measured_states, self.measured_command])
        return not np.any(c_p) and not np.any(np.asarray(d_p) @ feeds)

    def gain(self, z: np.ndarray) -> np.ndarray:
        """The law's transfer from its measurements to its commands at the control instants' ``z``, ``(F, n_u, n_m)``:
        with ``R = (z I - A_c)^-1``, the delay line's ``F(z) = sum_i F_i z^-i`` and ``C' = C_c + F C_p``,

        ``K(z) = (I - C' R E_c)^-1 (C' R B_c + D_c + F D_p)``."""
        z = np.asarray(z, dtype=complex)
        n_u, n_m = self.D.shape
        gain = np.broadcast_to(self.D, (z.size, n_u, n_m)).astype(complex)
        rows = np.broadcast_to(self.C, (z.size, n_u, self.n_states)).astype(complex)  # C'
        if self.preview is not None:
            c_p, d_p, taps = self.preview
            lags = z[:, None] ** -np.arange(1, len(taps) + 1)[None, :]  # (F, L)
            fir = np.tensordot(lags, taps, axes=(1, 0))  # F(z), (F, n_u, n_p)
            gain = gain + fir @ d_p
            rows = rows + fir @ c_p
        if self.n_states:
            resolvent = z[:, None, None] * np.eye(self.n_states)[None] - self.A[None]
            inputs = self.B if self.remembered is None else np.hstack([self.B, self.remembered])
            through = rows @ np.linalg.solve(resolvent, np.broadcast_to(inputs, (z.size, *inputs.shape)))
            gain = gain + through[:, :, :n_m]
            if self.remembered is not None:
                gain = np.linalg.solve(np.eye(n_u)[None] - through[:, :, n_m:], gain)
        return gain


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

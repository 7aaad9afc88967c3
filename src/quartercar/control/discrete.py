"""A linear digital controller as a discrete state-space system on named measurements.

What the exact sampled-data analysis (:mod:`quartercar.analysis.sampled`) consumes from a linear kind (its
``sampled`` hook): at each control instant ``t_k`` the controller samples its measurements, updates its state
and returns a command,

.. math:: m_k = M_x x(t_k) + M_u u_{held} + \\sigma \\odot \\nu_k, \\quad
          u_k = C_c \\xi_k + D_c m_k, \\quad \\xi_{k+1} = A_c \\xi_k + B_c m_k,

with ``x`` the plant's states (named), ``u_held`` the command in force just before the sample (the one the
loop's delay still applies), ``nu_k`` independent unit white noise at the control rate and ``sigma`` each
measurement's noise RMS. State feedback is the case without a state (``D_c = -K``, ``M_x = I``); the LQG's
current-estimator form with its command history, delay predictor, command low-pass and band-weighting filter
is another (:func:`from_lqg`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError

__all__ = ["DiscreteController", "state_feedback", "from_lqg", "DiscreteStateSpaceController"]


@dataclass(frozen=True)
class DiscreteController:
    """``u_k = C_c xi_k + D_c m_k``, ``xi_{k+1} = A_c xi_k + B_c m_k`` on ``m_k = M_x x + M_u u_held + sigma nu``.

    Attributes
    ----------
    A, B, C, D : ndarray
        ``(n_c, n_c)``, ``(n_c, n_m)``, ``(n_c,)``, ``(n_m,)``: the controller's state-space matrices.
    measured_states : ndarray, shape (n_m, n)
        ``M_x`` on the plant's states ``state_names``.
    measured_command : ndarray, shape (n_m,)
        ``M_u``: the held command's direct effect on each measurement (an accelerometer on the body feels it).
    noise_rms : ndarray, shape (n_m,)
        ``sigma``: white measurement noise at the control rate [measurement unit].
    state_names : tuple of str
        The plant states ``M_x`` refers to.
    measurements : tuple of str
        Names of the measurements (for messages and reports).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    measured_states: np.ndarray
    measured_command: np.ndarray
    noise_rms: np.ndarray
    state_names: tuple[str, ...]
    measurements: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        n_c, n_m = np.shape(self.B) if np.ndim(self.B) == 2 else (0, len(self.D))
        shapes = {
            "A": (np.shape(self.A), (n_c, n_c)),
            "C": (np.shape(self.C), (n_c,)),
            "D": (np.shape(self.D), (n_m,)),
            "measured_states": (np.shape(self.measured_states), (n_m, len(self.state_names))),
            "measured_command": (np.shape(self.measured_command), (n_m,)),
            "noise_rms": (np.shape(self.noise_rms), (n_m,)),
        }
        for name, (got, want) in shapes.items():
            if tuple(got) != want and not (0 in want and 0 in tuple(got) + (0,)):
                raise InputError(f"DiscreteController.{name} has shape {got}, expected {want}")

    @property
    def n_states(self) -> int:
        return int(np.shape(self.A)[0]) if np.ndim(self.A) == 2 else 0

    def on(self, state_names) -> np.ndarray:
        """``M_x`` on another ordering or superset of the plant's states (states it does not name: 0)."""
        rows = np.zeros((self.measured_states.shape[0], len(state_names)))
        index = list(state_names)
        for j, name in enumerate(self.state_names):
            if name not in index:
                raise InputError(f"the controller measures state '{name}', which the plant does not have")
            rows[:, index.index(name)] = self.measured_states[:, j]
        return rows

    def as_controller(self, delay_periods: int = 0, seed: int = 2) -> DiscreteStateSpaceController:
        """This law as a controller of the sampled-data engine (one call per control period); ``delay_periods``:
        the whole control periods of the loop's delay (which past command is in force at a sample)."""
        return DiscreteStateSpaceController(self, delay_periods, seed)


def state_feedback(gain: np.ndarray, state_names) -> DiscreteController:
    """``u_k = -K x(t_k)``: no state, every plant state measured without noise."""
    gain = np.asarray(gain, dtype=float)
    n = len(state_names)
    return DiscreteController(
        np.zeros((0, 0)),
        np.zeros((0, n)),
        np.zeros(0),
        -gain,
        np.eye(n),
        np.zeros(n),
        np.zeros(n),
        tuple(state_names),
        tuple(state_names),
    )


def from_lqg(controller, plant) -> DiscreteController:
    """The LQG of :class:`~quartercar.control.lqg.LqgController` after ``reset(plant, period)`` as a discrete system.

    Its state is ``[x^_(k-1), u_(k-1), ..., u_(k-q-2)]`` (the estimate, then the commands it remembers); the
    measurement ``y_k = C_x x + D u_(k-q-1) + noise`` is the sample, ``u_(k-q-1)`` the command in force when it is
    taken. Every step of :meth:`LqgController.command` (prior, update, delay predictor, low-pass) is linear in
    ``[state, y_k]``; the maps are built by applying those steps to the identity, so the two cannot differ.
    """
    c = controller
    n_e, q = c.phi.shape[0], c.q
    L = q + 2  # remembered commands u_(k-1) .. u_(k-q-2)
    n_m = c.C_x.shape[0]
    dim = n_e + L + n_m
    basis = np.eye(dim)
    estimate, history, y = basis[:n_e], basis[n_e : n_e + L], basis[n_e + L :]

    def h(i: int) -> np.ndarray:  # u_(k-i), i = 1 .. L, as a row over [state, y]
        return history[i - 1]

    held = h(q + 1)
    prior = c.phi @ estimate + np.outer(c.g_old, h(q + 2)) + np.outer(c.g_new, held)
    update = prior + c.M @ (y - c.C @ prior - np.outer(c.D, held))
    predicted = update
    for j in range(q):  # through the periods the delay still holds: u_(k-q+j-1), u_(k-q+j)
        predicted = c.phi @ predicted + np.outer(c.g_old, h(q - j + 1)) + np.outer(c.g_new, h(q - j))
    u = -c.K @ predicted + c.c_prev * h(1)
    new_state = np.vstack([update, u[None, :], history[: L - 1]])
    A, B = new_state[:, : n_e + L], new_state[:, n_e + L :]
    return DiscreteController(
        A,
        B,
        u[: n_e + L],
        u[n_e + L :],
        np.asarray(c.C_x, dtype=float),
        np.asarray(c.D, dtype=float),
        np.asarray(c.sigma, dtype=float),
        tuple(plant.state_names),
        tuple(c.sensors),
    )


class DiscreteStateSpaceController:
    """A :class:`DiscreteController` in the engine's loop: samples, noise, state update and command per period.

    ``delay_periods`` ``q``: the command in force when sample ``k`` is taken is ``u_(k-q-1)`` (a delay of ``q``
    whole periods and a remainder), which is what ``M_u`` multiplies.
    """

    name = "discrete"

    def __init__(self, law: DiscreteController, delay_periods: int = 0, seed: int = 2):
        self.law, self.q, self.seed = law, int(delay_periods), seed

    def reset(self, plant, control_period_s: float) -> None:
        self._rows = self.law.on(plant.state_names)
        self._state = np.zeros(self.law.n_states)
        self._history = np.zeros(self.q + 1)  # _history[i] = u_(k-1-i)
        self._rng = np.random.default_rng(self.seed)

    def run_compiled(self, lifted, road_force: np.ndarray, limits):
        """The whole loop compiled (:func:`quartercar.engine.kernels.discrete_loop`): ``(X, U)``, the same numbers
        as :meth:`command` per period (tested)."""
        from ..engine.kernels import discrete_loop

        law = self.law
        if lifted.delay_periods != self.q:
            raise InputError(
                f"the controller was made for a delay of {self.q} periods, the loop has {lifted.delay_periods}"
            )
        noise = self._rng.standard_normal((road_force.shape[0], law.noise_rms.size)) * law.noise_rms
        arrays = (lifted.phi_period, lifted.g_old, lifted.g_new, road_force)
        matrices = (self._rows, law.measured_command, law.A, law.B, law.C, law.D, noise)
        return discrete_loop(  # type: ignore[call-arg]  # numba types the dispatcher loosely
            *map(np.ascontiguousarray, arrays),
            self.q,
            *(np.ascontiguousarray(a, dtype=float) for a in matrices),
            limits.force_limit_n or 0.0,
            (limits.rate_limit_n_per_s or 0.0) * lifted.period_s,
        )

    def command(self, time_s: float, state: np.ndarray) -> float:
        law = self.law
        noise = law.noise_rms * self._rng.standard_normal(law.noise_rms.size)
        m = self._rows @ state + law.measured_command * self._history[self.q] + noise
        u = float(law.C @ self._state + law.D @ m)
        self._state = law.A @ self._state + law.B @ m
        self._history = np.roll(self._history, 1)
        self._history[0] = u
        return u
